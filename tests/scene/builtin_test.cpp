// The scenes built in code: counts, dimensions, lights, cameras and geometric invariants.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include <glm/gtc/constants.hpp>

#include "engine/scene/builtin.hpp"
#include "engine/scene/gltf.hpp"
#include "gpu_fixture.hpp"
#include "scene_test_util.hpp"

namespace {

namespace fs = std::filesystem;
using eng::scene::Bounds;
using eng::scene::Scene;

const float kPi = glm::pi<float>();

void expect_vec3_near(glm::vec3 actual, glm::vec3 expected, float tolerance = 1e-6f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

int mesh_index(const Scene& s, const std::string& name) {
    for (size_t i = 0; i < s.meshes.size(); ++i) {
        if (s.meshes[i].name == name) return int(i);
    }
    ADD_FAILURE() << "no mesh named " << name;
    return -1;
}

Bounds mesh_bounds(const Scene& s, int mesh) {
    Bounds b{glm::vec3(1e30f), glm::vec3(-1e30f)};
    for (const auto& d : s.draws) {
        if (int(d.mesh) != mesh) continue;
        for (uint32_t i = d.first_index; i < d.first_index + d.index_count; ++i) {
            b.min = glm::min(b.min, s.vertices[s.indices[i]].position);
            b.max = glm::max(b.max, s.vertices[s.indices[i]].position);
        }
    }
    return b;
}

const eng::scene::Material* material(const Scene& s, const std::string& name) {
    for (const auto& m : s.materials) {
        if (m.name == name) return &m;
    }
    return nullptr;
}

TEST(BuiltinScenes, Names) {
    EXPECT_EQ(eng::scene::builtin_scene_names(), (std::vector<std::string>{"atrium", "cornell"}));
    for (const std::string& name : eng::scene::builtin_scene_names()) {
        const Scene s = eng::scene::make_builtin_scene(name);
        EXPECT_EQ(s.name, name);
        EXPECT_TRUE(s.source.empty());
        EXPECT_TRUE(s.warnings.empty());
    }
}

TEST(BuiltinScenes, UnknownNameListsTheNames) {
    const std::string e = eng::test::error_of([] { eng::scene::make_builtin_scene("sponza"); });
    EXPECT_CONTAINS(e, "'sponza'");
    EXPECT_CONTAINS(e, "atrium");
    EXPECT_CONTAINS(e, "cornell");
}

// ---- Cornell box ----------------------------------------------------------------------------

TEST(BuiltinScenes, CornellCounts) {
    const Scene s = eng::scene::cornell_box();
    ASSERT_EQ(s.meshes.size(), 4u);
    EXPECT_EQ(s.meshes[0].name, "cornell_room");
    EXPECT_EQ(s.meshes[0].primitives, 3u);
    EXPECT_EQ(s.meshes[1].name, "short_block");
    EXPECT_EQ(s.meshes[2].name, "tall_block");
    EXPECT_EQ(s.meshes[3].name, "exterior_shell");
    EXPECT_EQ(s.draws.size(), 6u);
    EXPECT_EQ(s.materials.size(), 4u);
    EXPECT_EQ(s.triangle_count(), 50u);
    EXPECT_EQ(s.node_count, 6u);
    EXPECT_EQ(s.lights.size(), 1u);
    EXPECT_EQ(s.cameras.size(), 1u);
    EXPECT_TRUE(s.textures.empty());
}

TEST(BuiltinScenes, CornellGeometryIsConsistent) {
    eng::test::expect_valid_geometry(eng::scene::cornell_box(), /*check_winding=*/true);
}

TEST(BuiltinScenes, CornellDimensions) {
    const Scene s = eng::scene::cornell_box();
    const Bounds room = mesh_bounds(s, mesh_index(s, "cornell_room"));
    EXPECT_NEAR(room.size().x, 0.556f, 1e-6f);  // interior width (ceiling and back wall top)
    EXPECT_NEAR(room.size().y, 0.5488f, 1e-6f);
    EXPECT_NEAR(room.size().z, 0.5592f, 1e-6f);
    expect_vec3_near(room.min, {-0.278f, 0.0f, -0.5592f});
    expect_vec3_near(room.max, {0.278f, 0.5488f, 0.0f});
    EXPECT_NEAR(mesh_bounds(s, mesh_index(s, "short_block")).max.y, 0.165f, 1e-6f);
    EXPECT_NEAR(mesh_bounds(s, mesh_index(s, "tall_block")).max.y, 0.33f, 1e-6f);
    const Bounds shell = mesh_bounds(s, mesh_index(s, "exterior_shell"));
    expect_vec3_near(shell.min, {-0.283f, -0.005f, -0.5642f});
    expect_vec3_near(shell.max, {0.283f, 0.5538f, 0.0f});
    const Bounds all = s.bounds();
    expect_vec3_near(all.min, shell.min);
    expect_vec3_near(all.max, shell.max);
}

TEST(BuiltinScenes, CornellCeilingHasTheHole) {
    const Scene s = eng::scene::cornell_box();
    // Ceiling triangles: at y = 548.8 mm facing down.
    double area = 0.0;
    auto covers = [&](glm::vec3 p) {
        return eng::test::ray_hits(s, p - glm::vec3(0, 0.01f, 0), {0, 1, 0}, 0.0f, 0.02f);
    };
    for (size_t t = 0; t < s.indices.size(); t += 3) {
        const auto& a = s.vertices[s.indices[t]];
        const auto& b = s.vertices[s.indices[t + 1]];
        const auto& c = s.vertices[s.indices[t + 2]];
        if (std::abs(a.position.y - 0.5488f) < 1e-6f && std::abs(b.position.y - 0.5488f) < 1e-6f &&
            std::abs(c.position.y - 0.5488f) < 1e-6f) {
            EXPECT_NEAR(a.normal.y, -1.0f, 1e-6f);
            area += 0.5 * glm::length(glm::cross(b.position - a.position, c.position - a.position));
        }
    }
    EXPECT_NEAR(area, 0.556 * 0.5592 - 0.25 * 0.25, 1e-6);
    // The hole is centred where the published light was: x = 0, z = -279.5 mm.
    EXPECT_FALSE(covers({0.0f, 0.5488f, -0.2795f}));
    EXPECT_FALSE(covers({0.12f, 0.5488f, -0.16f}));
    EXPECT_FALSE(covers({-0.12f, 0.5488f, -0.40f}));
    EXPECT_TRUE(covers({0.0f, 0.5488f, -0.14f}));
    EXPECT_TRUE(covers({0.13f, 0.5488f, -0.2795f}));
    EXPECT_TRUE(covers({0.0f, 0.5488f, -0.42f}));
    // And the sun's beam through it reaches the floor (clear of the blocks) untouched.
    const glm::vec3 to_sun = -s.lights[0].direction;
    const glm::vec3 floor_spot = glm::vec3(0.1f, 0.5488f, -0.2f) - to_sun * (0.5488f / to_sun.y);
    EXPECT_NEAR(floor_spot.y, 0.0f, 1e-6f);
    EXPECT_FALSE(eng::test::ray_hits(s, floor_spot, to_sun, 1e-4f, 10.0f));
    EXPECT_TRUE(eng::test::ray_hits(s, floor_spot + glm::vec3(0.2f, 0, 0), to_sun, 1e-4f, 10.0f));
}

TEST(BuiltinScenes, CornellMaterialsMatchSceneInfo) {
    const Scene s = eng::scene::cornell_box();
    const std::map<std::string, glm::vec3> albedo{{"cornell_white", {0.725f, 0.71f, 0.68f}},
                                                  {"cornell_red", {0.63f, 0.065f, 0.05f}},
                                                  {"cornell_green", {0.14f, 0.45f, 0.091f}},
                                                  {"exterior", {0.0f, 0.0f, 0.0f}}};
    for (const auto& [name, rgb] : albedo) {
        const auto* m = material(s, name);
        ASSERT_NE(m, nullptr) << name;
        EXPECT_EQ(glm::vec3(m->base_color), rgb) << name;
        EXPECT_EQ(m->base_color.a, 1.0f);
        EXPECT_EQ(m->metallic, 0.0f);
        EXPECT_EQ(m->roughness, 1.0f);
        EXPECT_EQ(m->emissive, glm::vec3(0.0f));
    }
    // The red wall is on the left (-X) seen from the camera, the green one on the right.
    for (const auto& d : s.draws) {
        const std::string& name = s.materials[d.material].name;
        const glm::vec3 n = s.vertices[s.indices[d.first_index]].normal;
        if (name == "cornell_red") {
            EXPECT_GT(n.x, 0.99f);
        }
        if (name == "cornell_green") {
            EXPECT_LT(n.x, -0.99f);
        }
    }
}

TEST(BuiltinScenes, CornellLightAndCamera) {
    const Scene s = eng::scene::cornell_box();
    ASSERT_EQ(s.lights.size(), 1u);
    const auto& sun = s.lights[0];
    expect_vec3_near(sun.direction, {-0.33682409f, -0.93969262f, 0.05939117f}, 1e-6f);
    EXPECT_NEAR(glm::length(sun.direction), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::degrees(std::asin(-sun.direction.y)), 70.0f, 1e-3f);
    EXPECT_EQ(sun.color, glm::vec3(1.0f));
    EXPECT_FLOAT_EQ(sun.irradiance, kPi);

    ASSERT_EQ(s.cameras.size(), 1u);
    const auto& c = s.cameras[0];
    expect_vec3_near(c.position, {0.0f, 0.273f, 0.8f});
    expect_vec3_near(c.forward, {0, 0, -1});
    expect_vec3_near(c.up, {0, 1, 0});
    EXPECT_NEAR(glm::degrees(c.vertical_fov), 39.3076f, 1e-4f);
    EXPECT_FLOAT_EQ(c.aspect, 4.0f / 3.0f);
    EXPECT_FLOAT_EQ(c.znear, 0.01f);
    EXPECT_FLOAT_EQ(c.zfar, 10.0f);
    // In front of the open side, within the box's width and height, looking in.
    const Bounds b = s.bounds();
    EXPECT_GT(c.position.x, b.min.x);
    EXPECT_LT(c.position.x, b.max.x);
    EXPECT_GT(c.position.y, b.min.y);
    EXPECT_LT(c.position.y, b.max.y);
    EXPECT_GT(c.position.z, b.max.z);
    EXPECT_TRUE(eng::test::ray_hits(s, c.position, c.forward, 0.0f, 10.0f));
}

// Triangles of one (mesh, material) group as rounded, rotation-canonical tuples, so the same
// triangles compare equal whatever order and starting vertex they come in.
using Key = std::array<int64_t, 9>;
std::map<std::string, std::vector<Key>> triangle_sets(const Scene& s, bool reverse_shell) {
    std::map<std::string, std::vector<Key>> out;
    for (const auto& d : s.draws) {
        const std::string group = s.meshes[d.mesh].name + "/" + s.materials[d.material].name;
        const bool reverse = reverse_shell && s.meshes[d.mesh].name == "exterior_shell";
        for (uint32_t t = d.first_index; t < d.first_index + d.index_count; t += 3) {
            std::array<std::array<int64_t, 3>, 3> v;
            for (int k = 0; k < 3; ++k) {
                const glm::vec3 p =
                    s.vertices[s.indices[t + uint32_t(reverse ? 2 - k : k)]].position;
                for (int c = 0; c < 3; ++c) v[size_t(k)][size_t(c)] = std::llround(p[c] * 1e4f);
            }
            const size_t first = size_t(std::min_element(v.begin(), v.end()) - v.begin());
            Key key;
            for (size_t k = 0; k < 3; ++k) {
                for (size_t c = 0; c < 3; ++c) key[k * 3 + c] = v[(first + k) % 3][c];
            }
            out[group].push_back(key);
        }
        std::sort(out[group].begin(), out[group].end());
    }
    return out;
}

TEST(BuiltinScenes, CornellMatchesSharedBlenderScene) {
    const fs::path path = eng::test::shared_scene("blender-cornell-sun/cornell.gltf");
    if (path.empty()) {
        GTEST_SKIP() << "../shared/scenes/blender-cornell-sun/cornell.gltf is absent; skipping";
    }
    const Scene ours = eng::scene::cornell_box();
    const Scene blender = eng::scene::load_gltf(path);
    EXPECT_EQ(ours.triangle_count(), blender.triangle_count());
    EXPECT_EQ(ours.vertices.size(), blender.vertices.size());
    ASSERT_EQ(ours.meshes.size(), blender.meshes.size());
    for (size_t i = 0; i < ours.meshes.size(); ++i) {
        EXPECT_EQ(ours.meshes[i].name, blender.meshes[i].name);
        EXPECT_EQ(ours.meshes[i].primitives, blender.meshes[i].primitives);
    }
    ASSERT_EQ(ours.materials.size(), blender.materials.size());
    for (size_t i = 0; i < ours.materials.size(); ++i) {
        EXPECT_EQ(ours.materials[i].name, blender.materials[i].name);
        for (int c = 0; c < 4; ++c) {
            EXPECT_NEAR(ours.materials[i].base_color[c], blender.materials[i].base_color[c], 1e-6f);
        }
    }
    // Same triangles, same winding; our shell faces away from the box where Blender's faces
    // into it, so its triangles compare reversed.
    const auto a = triangle_sets(ours, /*reverse_shell=*/true);
    const auto b = triangle_sets(blender, /*reverse_shell=*/false);
    ASSERT_EQ(a.size(), b.size());
    for (const auto& [group, tris] : b) {
        ASSERT_TRUE(a.count(group)) << group;
        EXPECT_EQ(a.at(group), tris) << group;
    }
    expect_vec3_near(ours.lights[0].direction, blender.lights[0].direction, 1e-6f);
    EXPECT_NEAR(ours.lights[0].irradiance, blender.lights[0].irradiance, 1e-5f);
    expect_vec3_near(ours.cameras[0].position, blender.cameras[0].position, 1e-6f);
    expect_vec3_near(ours.cameras[0].forward, blender.cameras[0].forward, 1e-6f);
    EXPECT_NEAR(ours.cameras[0].vertical_fov, blender.cameras[0].vertical_fov, 1e-6f);
    EXPECT_NEAR(ours.bounds().min.x, blender.bounds().min.x, 1e-6f);
    EXPECT_NEAR(ours.bounds().max.y, blender.bounds().max.y, 1e-6f);
}

TEST(BuiltinScenes, CornellFaceNormalsMatchSharedBlenderScene) {
    const fs::path path = eng::test::shared_scene("blender-cornell-sun/cornell.gltf");
    if (path.empty()) {
        GTEST_SKIP() << "../shared/scenes/blender-cornell-sun/cornell.gltf is absent; skipping";
    }
    const Scene ours = eng::scene::cornell_box();
    const Scene blender = eng::scene::load_gltf(path);
    // For each triangle of ours, the Blender triangle with the same centroid has the same
    // normal (negated for the shell).
    auto centroids = [](const Scene& s, bool negate_shell) {
        std::vector<std::pair<glm::vec3, glm::vec3>> out;
        for (const auto& d : s.draws) {
            const bool shell = negate_shell && s.meshes[d.mesh].name == "exterior_shell";
            for (uint32_t t = d.first_index; t < d.first_index + d.index_count; t += 3) {
                const auto& a = s.vertices[s.indices[t]];
                const auto& b = s.vertices[s.indices[t + 1]];
                const auto& c = s.vertices[s.indices[t + 2]];
                out.emplace_back((a.position + b.position + c.position) / 3.0f,
                                 shell ? -a.normal : a.normal);
            }
        }
        return out;
    };
    const auto mine = centroids(ours, true), theirs = centroids(blender, false);
    for (const auto& face : mine) {
        // (Not a structured binding: clang 14, the sanitize build's, cannot capture one.)
        const auto match = std::find_if(theirs.begin(), theirs.end(), [&](const auto& t) {
            return glm::length(t.first - face.first) < 1e-5f;
        });
        ASSERT_NE(match, theirs.end());
        expect_vec3_near(face.second, match->second, 1e-3f);
    }
}

// ---- Atrium ---------------------------------------------------------------------------------

TEST(BuiltinScenes, AtriumCounts) {
    const Scene s = eng::scene::atrium();
    EXPECT_EQ(s.name, "atrium");
    EXPECT_LT(s.triangle_count(), 60000u);
    EXPECT_GT(s.triangle_count(), 2000u);
    EXPECT_EQ(s.lights.size(), 1u);
    EXPECT_EQ(s.cameras.size(), 1u);
    EXPECT_EQ(s.node_count, s.meshes.size() + 2);
    uint32_t primitives = 0;
    for (const auto& m : s.meshes) primitives += m.primitives;
    EXPECT_EQ(primitives, s.draws.size());
    std::cout << "atrium: " << s.triangle_count() << " triangles, " << s.vertices.size()
              << " vertices, " << s.meshes.size() << " meshes, " << s.draws.size() << " draws, "
              << s.materials.size() << " materials\n";
}

TEST(BuiltinScenes, AtriumHasRedGreenAndBlueCurtains) {
    const Scene s = eng::scene::atrium();
    std::array<int, 3> saturated{};  // draws whose material is dominated by R, G, B
    for (const auto& d : s.draws) {
        const glm::vec3 c(s.materials[d.material].base_color);
        for (int k = 0; k < 3; ++k) {
            if (c[k] >= 0.5f && c[(k + 1) % 3] <= 0.15f && c[(k + 2) % 3] <= 0.15f) ++saturated[k];
        }
    }
    EXPECT_GT(saturated[0], 0) << "no red material in use";
    EXPECT_GT(saturated[1], 0) << "no green material in use";
    EXPECT_GT(saturated[2], 0) << "no blue material in use";
    for (const auto& m : s.materials) {
        // What it reflects (a translucent sheet: what it does not pass), and with what it passes
        // no more than what it receives.
        const glm::vec3 reflected = glm::vec3(m.base_color) * (1.0f - m.transmission);
        const glm::vec3 passed = m.transmission * m.transmission_color;
        EXPECT_LE(std::max({reflected.r, reflected.g, reflected.b}), 0.75f) << m.name;
        for (int k = 0; k < 3; ++k) EXPECT_LE(reflected[k] + passed[k], 1.0f) << m.name;
        if (m.name == "stone" || m.name == "column_stone") {
            EXPECT_GE(m.base_color.r, 0.5f);
            EXPECT_LE(m.base_color.r, 0.7f);
        }
        if (m.name == "floor") {
            EXPECT_GE(m.base_color.g, 0.4f);
            EXPECT_LE(m.base_color.g, 0.5f);
        }
    }
}

TEST(BuiltinScenes, AtriumHasOneSheerCurtainOnItsSunlitSide) {
    const Scene s = eng::scene::atrium();
    int sheer = 0;
    for (const auto& m : s.materials) {
        if (m.transmission > 0.0f) {
            ++sheer;
            EXPECT_EQ(m.name, "curtain_sheer");
            EXPECT_FLOAT_EQ(m.transmission, 0.6f);
        }
    }
    EXPECT_EQ(sheer, 1);
    // Its draw faces the sun on the north (+Z) arcade.
    const glm::vec3 to_sun = -s.lights.at(0).direction;
    bool lit = false;
    for (const auto& d : s.draws) {
        if (s.materials[d.material].name != "curtain_sheer") continue;
        for (uint32_t i = 0; i < d.index_count; ++i) {
            const auto& v = s.vertices[s.indices[d.first_index + i]];
            EXPECT_GT(v.position.z, 0.0f);
            lit |= glm::dot(v.normal, to_sun) > 0.3f;
        }
    }
    EXPECT_TRUE(lit);
}

TEST(BuiltinScenes, AtriumGeometryIsConsistent) {
    eng::test::expect_valid_geometry(eng::scene::atrium(), /*check_winding=*/true);
}

TEST(BuiltinScenes, AtriumBounds) {
    const Bounds b = eng::scene::atrium().bounds();
    expect_vec3_near(b.min, {-15.5f, 0.0f, -12.0f}, 1e-4f);
    expect_vec3_near(b.max, {15.5f, 13.0f, 12.0f}, 1e-4f);
}

TEST(BuiltinScenes, AtriumLightAndCamera) {
    const Scene s = eng::scene::atrium();
    const auto& sun = s.lights[0];
    EXPECT_NEAR(glm::length(sun.direction), 1.0f, 1e-6f);
    const float elevation = glm::degrees(std::asin(-sun.direction.y));
    EXPECT_GE(elevation, 55.0f);
    EXPECT_LE(elevation, 65.0f);
    // Across the short (Z) axis, mostly.
    EXPECT_GT(std::abs(sun.direction.z), 2.0f * std::abs(sun.direction.x));
    EXPECT_FLOAT_EQ(sun.irradiance, kPi);
    EXPECT_EQ(sun.color, glm::vec3(1.0f));

    const auto& c = s.cameras[0];
    const Bounds b = s.bounds();
    EXPECT_TRUE(glm::all(glm::greaterThan(c.position, b.min)));
    EXPECT_TRUE(glm::all(glm::lessThan(c.position, b.max)));
    EXPECT_GE(c.position.y, 1.6f);
    EXPECT_LE(c.position.y, 2.0f);
    EXPECT_GT(std::abs(c.position.x), 10.0f);                               // near one end
    EXPECT_LT(std::abs(c.position.z), 7.0f);                                // in the courtyard
    EXPECT_GT(c.forward.x * -c.position.x, 0.9f * std::abs(c.position.x));  // down the long axis
    EXPECT_NEAR(glm::length(c.forward), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::length(c.up), 1.0f, 1e-6f);
    EXPECT_NEAR(glm::dot(c.forward, c.up), 0.0f, 1e-6f);
    EXPECT_GT(c.up.y, 0.9f);
}

TEST(BuiltinScenes, AtriumSunLightsOneArcadeAndShadowsTheOther) {
    const Scene s = eng::scene::atrium();
    const glm::vec3 to_sun = -s.lights[0].direction;
    auto lit = [&](glm::vec3 p) { return !eng::test::ray_hits(s, p, to_sun, 1e-3f, 1000.0f); };
    // The facade band above a curtain-free bay's arch (bay 4, x = 0), on both sides.
    EXPECT_TRUE(lit({0.0f, 5.4f, 6.999f}));
    EXPECT_FALSE(lit({0.0f, 5.4f, -6.999f}));
    // Upper storey facades.
    EXPECT_TRUE(lit({0.0f, 10.2f, 6.999f}));
    EXPECT_FALSE(lit({0.0f, 10.2f, -6.999f}));
    // The courtyard floor: sunlit near the north arcade, shadowed near the south one.
    EXPECT_TRUE(lit({0.0f, 0.001f, 4.0f}));
    EXPECT_FALSE(lit({0.0f, 0.001f, -4.0f}));
    // The south galleries get no direct sun.
    EXPECT_FALSE(lit({0.0f, 0.001f, -9.5f}));
    EXPECT_FALSE(lit({0.0f, 6.001f, -9.5f}));
    // A north curtain (bay 3, x ~ -3.33) is in the sun.
    EXPECT_TRUE(lit({-3.33f, 4.0f, 6.3f}));
}

TEST(BuiltinScenes, AtriumGalleriesAreRoofedAndTheCourtyardIsOpen) {
    const Scene s = eng::scene::atrium();
    const glm::vec3 up(0, 1, 0);
    for (float z : {9.5f, -9.5f}) {
        EXPECT_TRUE(eng::test::ray_hits(s, {0.0f, 1.0f, z}, up, 0.0f, 100.0f));
        EXPECT_TRUE(eng::test::ray_hits(s, {0.0f, 7.0f, z}, up, 0.0f, 100.0f));
        // Enclosed behind: the outer wall.
        EXPECT_TRUE(eng::test::ray_hits(s, {0.0f, 2.0f, z}, {0, 0, z > 0 ? 1 : -1}, 0.0f, 100.0f));
    }
    EXPECT_FALSE(eng::test::ray_hits(s, {0.0f, 1.0f, 0.0f}, up, 0.0f, 100.0f));
    EXPECT_FALSE(eng::test::ray_hits(s, {-13.0f, 1.7f, 5.0f}, up, 0.0f, 100.0f));
    // The camera sees the far end wall down the courtyard.
    const auto& c = s.cameras[0];
    EXPECT_TRUE(eng::test::ray_hits(s, c.position, {1, 0, 0}, 0.0f, 100.0f));
}

}  // namespace
