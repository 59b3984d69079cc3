// Glossy reflections (Settings::glossy): a mirror floor against the radiance of the sunlit wall
// it reflects (a scene built here), nothing added to Lambert scenes and no node when off, and
// the registry's stage.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "direct/direct_lighting.hpp"
#include "engine/graph/executor.hpp"
#include "engine/scene/builtin.hpp"
#include "engine/scene/gpu_scene.hpp"
#include "gpu_fixture.hpp"
#include "lpv/lpv_module.hpp"
#include "lpv_gpu_util.hpp"
#include "samples/renderer.hpp"

namespace eng::test {
namespace {

constexpr float kPi = 3.14159265f;
constexpr float kWallZ = -4.0f, kWallHeight = 3.0f, kWallAlbedo = 0.8f;

// A mirror floor (metallic, roughness 0.05, white) at y = 0 and, across its far end, a white
// Lambert wall facing +Z; open above and at the sides.
scene::Scene mirror_room() {
    scene::Scene s;
    s.name = "mirror";
    scene::Material mirror{"mirror", glm::vec4(1.0f)};
    mirror.metallic = 1.0f;
    mirror.roughness = 0.05f;
    s.materials.push_back(mirror);
    s.materials.push_back({"white", glm::vec4(glm::vec3(kWallAlbedo), 1.0f)});
    const auto quad = [&](std::array<glm::vec3, 4> c, glm::vec3 n, uint32_t material) {
        add_quad(s, c, n, material);
    };
    quad({glm::vec3(-10, 0, 10), glm::vec3(10, 0, 10), glm::vec3(10, 0, kWallZ),
          glm::vec3(-10, 0, kWallZ)},
         glm::vec3(0, 1, 0), 0);
    quad({glm::vec3(-10, 0, kWallZ), glm::vec3(10, 0, kWallZ), glm::vec3(10, kWallHeight, kWallZ),
          glm::vec3(-10, kWallHeight, kWallZ)},
         glm::vec3(0, 0, 1), 1);
    scene::DirectionalLight sun;
    sun.direction = glm::normalize(glm::vec3(0.0f, -0.5f, -1.0f));
    s.lights.push_back(sun);
    s.node_count = uint32_t(s.meshes.size()) + 1;
    return s;
}

struct Frame {
    img::Image indirect, depth;
    std::vector<std::string> nodes;
};

Frame render(vk::Context& context, const scene::Scene& s, const scene::Camera& camera, bool glossy,
             uint32_t w, uint32_t h, lpv::Resolve resolve = lpv::Resolve::Half) {
    samples::Renderer r(context, s);
    r.settings.width = w;
    r.settings.height = h;
    r.settings.lpv.glossy = glossy;
    r.settings.lpv.resolve = resolve;  // the glossy reflections' resolution too
    r.render(camera, s.lights.at(0), {"indirect", "depth"});
    Frame f{r.layer("indirect"), r.layer("depth"), {}};
    for (const auto& t : r.timings()) f.nodes.push_back(t.name);
    return f;
}

bool has(const std::vector<std::string>& nodes, const std::string& name) {
    return std::find(nodes.begin(), nodes.end(), name) != nodes.end();
}

// The mirror floor's glossy light in `on` against the wall's radiance `wall` where the mirror
// ray meets the wall, and against nothing where it passes over it.
void check_mirror(const Frame& on, const Frame& off, const scene::Camera& camera,
                  const scene::CameraMatrices& m, float wall);

class Glossy : public GpuTest {};

TEST_F(Glossy, AMirrorFloorShowsTheWallsRadianceWhereItsReflectionMeetsTheWallAndNothingAbove) {
    const scene::Scene s = mirror_room();
    scene::Camera camera;
    camera.position = glm::vec3(0.0f, 1.5f, 6.0f);
    camera.forward = glm::normalize(glm::vec3(0.0f, -0.7f, -1.0f));  // 35 degrees down
    camera.up =
        glm::normalize(glm::cross(glm::cross(camera.forward, glm::vec3(0, 1, 0)), camera.forward));
    camera.vertical_fov = 0.9f;
    camera.zfar = 100.0f;
    const uint32_t w = 96, h = 64;
    const Frame off = render(context(), s, camera, false, w, h);
    EXPECT_FALSE(has(off.nodes, "lpv.glossy"));
    // The wall's radiance: albedo / pi of the sun's irradiance on it. The mirror's reflectance
    // is 1 (a white metal).
    const float wall = kWallAlbedo / kPi * s.lights[0].irradiance *
                       glm::dot(-s.lights[0].direction, glm::vec3(0, 0, 1));
    const scene::CameraMatrices m = scene::camera_matrices(camera, float(w) / float(h));
    for (lpv::Resolve resolve : {lpv::Resolve::Half, lpv::Resolve::Full}) {
        SCOPED_TRACE(resolve == lpv::Resolve::Half ? "half resolution" : "full resolution");
        check_mirror(render(context(), s, camera, true, w, h, resolve), off, camera, m, wall);
    }
}

void check_mirror(const Frame& on, const Frame& off, const scene::Camera& camera,
                  const scene::CameraMatrices& m, float wall) {
    EXPECT_TRUE(has(on.nodes, "lpv.glossy"));
    const uint32_t w = on.depth.width, h = on.depth.height;
    double wall_sum = 0.0, sky_sum = 0.0, worst_low = 1e9, worst_high = 0.0;
    size_t wall_pixels = 0, sky_pixels = 0;
    for (uint32_t y = 0; y < h; ++y) {
        for (uint32_t x = 0; x < w; ++x) {
            const float depth = on.depth.at(x, y)[0];
            if (depth >= 1.0f) continue;
            const glm::vec3 p = pixel_position(m.inv_view_proj, x, y, w, h, depth);
            if (p.y > 0.01f || p.z < kWallZ + 0.5f) continue;  // the floor, off the wall's foot
            const glm::vec3 r =
                glm::reflect(glm::normalize(p - camera.position), glm::vec3(0, 1, 0));
            const float t = (kWallZ - p.z) / r.z;
            const glm::vec3 at = p + t * r;
            const float lum = on.indirect.at(x, y)[1];  // white: every channel alike
            ASSERT_TRUE(std::isfinite(lum));
            EXPECT_EQ(off.indirect.at(x, y)[1], 0.0f) << "a metal reflects nothing diffusely";
            if (at.y > 1.0f && at.y < kWallHeight - 1.0f && std::abs(at.x) < 8.0f) {
                wall_sum += lum / wall;
                worst_low = std::min(worst_low, double(lum / wall));
                worst_high = std::max(worst_high, double(lum / wall));
                ++wall_pixels;
            } else if (at.y > kWallHeight + 2.0f || r.z >= 0.0f) {
                sky_sum += lum / wall;
                ++sky_pixels;
            }
        }
    }
    ASSERT_GT(wall_pixels, 300u);
    ASSERT_GT(sky_pixels, 100u);
    const double wall_mean = wall_sum / double(wall_pixels),
                 sky_mean = sky_sum / double(sky_pixels);
    std::printf(
        "mirror floor: %zu pixels see the wall, %.3f of its radiance (%.3f-%.3f); %zu see the "
        "sky, %.4f\n",
        wall_pixels, wall_mean, worst_low, worst_high, sky_pixels, sky_mean);
    EXPECT_GT(wall_mean, 0.75);
    EXPECT_LT(wall_mean, 1.33);
    EXPECT_GT(worst_low, 0.4);
    EXPECT_LT(worst_high, 2.0);
    EXPECT_LT(sky_mean, 0.05);
}

TEST_F(Glossy, OnItChangesNothingInALambertSceneAndOffItBuildsNoNode) {
    const scene::Scene cornell = scene::cornell_box();  // every material has roughness 1
    const Frame off = render(context(), cornell, cornell.cameras.at(0), false, 64, 48);
    const Frame on = render(context(), cornell, cornell.cameras.at(0), true, 64, 48);
    EXPECT_FALSE(has(off.nodes, "lpv.glossy"));
    EXPECT_TRUE(has(on.nodes, "lpv.glossy"));
    ASSERT_EQ(on.indirect.pixels.size(), off.indirect.pixels.size());
    EXPECT_EQ(std::memcmp(on.indirect.pixels.data(), off.indirect.pixels.data(),
                          on.indirect.pixels.size() * sizeof(float)),
              0);
}

TEST_F(Glossy, ARegistryBuildTakesItAsAStageAfterTheResolve) {
    CornellRegistry c(context());
    c.gi.settings.glossy = true;
    const auto build = [&](bool resolve_first) {
        c.run(pipelines(), [&](rg::RenderGraph& graph) {
            if (resolve_first) c.registry.build(graph, "gi", "compute-gather");
            c.registry.build(graph, "gi.glossy", "on");
        });
    };
    EXPECT_NO_THROW(build(true));
    try {
        build(false);
        FAIL() << "the glossy reflections were set up before the resolve";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("lighting.indirect"), std::string::npos) << e.what();
    }
    c.gi.settings.glossy = false;
    try {
        build(true);
        FAIL() << "the stage was built with Settings::glossy off";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("Settings::glossy"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace eng::test
