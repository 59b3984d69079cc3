// The glTF files made by other tools in ../shared/scenes load with the counts their README lists.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>

#include "engine/scene/gltf.hpp"
#include "gpu_fixture.hpp"
#include "scene_test_util.hpp"

namespace {

namespace fs = std::filesystem;
using eng::scene::Scene;

struct Expected {
    const char* file;
    size_t meshes, primitives, materials, nodes, cameras, lights;
    // The loader's warnings this file must give, each by a fragment; any other fails.
    std::vector<std::string> warnings = {};
};

using eng::test::shared_scene;

#define SKIP_IF_ABSENT(path, relative)                                                  \
    if ((path).empty()) {                                                               \
        GTEST_SKIP() << "../shared/scenes/" << (relative)                               \
                     << " is absent (no shared folder next to the checkout); skipping"; \
    }

void expect_counts(const Expected& e) {
    const fs::path path = shared_scene(e.file);
    SKIP_IF_ABSENT(path, e.file);
    const Scene s = eng::scene::load_gltf(path);
    size_t primitives = 0;
    for (const auto& m : s.meshes) primitives += m.primitives;
    EXPECT_EQ(s.meshes.size(), e.meshes);
    EXPECT_EQ(primitives, e.primitives);
    EXPECT_EQ(s.materials.size(), e.materials);
    EXPECT_EQ(s.node_count, e.nodes);
    EXPECT_EQ(s.cameras.size(), e.cameras);
    EXPECT_EQ(s.lights.size(), e.lights);
    EXPECT_EQ(s.source, path);
    EXPECT_FALSE(s.vertices.empty());
    EXPECT_GE(s.draws.size(), e.primitives);
    eng::test::expect_valid_geometry(s, /*check_winding=*/false);
    std::vector<bool> seen(e.warnings.size(), false);
    for (const std::string& w : s.warnings) {
        bool expected = false;
        for (size_t i = 0; i < e.warnings.size(); ++i) {
            if (w.find(e.warnings[i]) != std::string::npos) expected = seen[i] = true;
        }
        if (!expected) ADD_FAILURE() << "unexpected warning: " << w;
    }
    for (size_t i = 0; i < e.warnings.size(); ++i) {
        EXPECT_TRUE(seen[i]) << "expected a warning with \"" << e.warnings[i] << "\"";
    }
}

TEST(GltfShared, CornellBoxOriginal) {
    expect_counts({"cornell-box-original/CornellBox-Original.gltf", 1, 8, 8, 1, 0, 0});
    const fs::path path = shared_scene("cornell-box-original/CornellBox-Original.gltf");
    if (path.empty()) return;
    const Scene s = eng::scene::load_gltf(path);
    // The light material is emissive, the rest are not.
    int emissive = 0;
    for (const auto& m : s.materials) emissive += m.emissive != glm::vec3(0.0f);
    EXPECT_EQ(emissive, 1);
    // The node's +90 degree X rotation turns the exported Z-up box to Y up.
    EXPECT_GT(s.bounds().size().y, 1.5f);
}

TEST(GltfShared, CornellBoxNvpro) {
    // Its one texture names image 0, but the file has no images (glTF-Validator: an error). No
    // material uses the texture, so the file renders as its author meant: a warning, not an
    // error. Its glass sphere (alpha 0.3, BLEND) is drawn opaque: a warning too.
    expect_counts({"cornell-box-nvpro/cornellBox.gltf",
                   9,
                   9,
                   9,
                   11,
                   1,
                   0,
                   {"textures[0].source is 0, but the file has 0 images",
                    "'sphere_instance_material' (7): alphaMode BLEND is drawn OPAQUE"}});
    const fs::path path = shared_scene("cornell-box-nvpro/cornellBox.gltf");
    if (path.empty()) return;
    const Scene s = eng::scene::load_gltf(path);
    EXPECT_EQ(s.draws.size(), 10u);  // mesh 1 is instanced twice
    ASSERT_EQ(s.cameras.size(), 1u);
    EXPECT_NEAR(s.cameras[0].position.z, 19.992f, 1e-3f);
    EXPECT_NEAR(s.cameras[0].vertical_fov, 0.71754f, 1e-4f);
    float max_emissive = 0.0f;
    for (const auto& m : s.materials) max_emissive = std::max(max_emissive, m.emissive.x);
    EXPECT_FLOAT_EQ(max_emissive, 3.0f);
}

TEST(GltfShared, BlenderCornellSun) {
    expect_counts({"blender-cornell-sun/cornell.gltf", 4, 6, 4, 6, 1, 1});
}

TEST(GltfShared, BlenderCornellSunLightAndCameraMatchSceneInfo) {
    const fs::path path = shared_scene("blender-cornell-sun/cornell.gltf");
    SKIP_IF_ABSENT(path, "blender-cornell-sun/cornell.gltf");
    const fs::path info_path = path.parent_path() / "scene_info.json";
    ASSERT_TRUE(fs::exists(info_path));
    std::ifstream in(info_path);
    const nlohmann::json info = nlohmann::json::parse(in);
    const Scene s = eng::scene::load_gltf(path);

    ASSERT_EQ(s.lights.size(), 1u);
    const auto& sun = s.lights[0];
    const auto& travel = info["sun"]["direction_of_travel_gltf_yup"];
    EXPECT_NEAR(sun.direction.x, travel[0].get<float>(), 1e-5f);
    EXPECT_NEAR(sun.direction.y, travel[1].get<float>(), 1e-5f);
    EXPECT_NEAR(sun.direction.z, travel[2].get<float>(), 1e-5f);
    EXPECT_NEAR(glm::length(sun.direction), 1.0f, 1e-6f);
    EXPECT_NEAR(sun.irradiance, 2145.7078f / 683.0f, 1e-4f);
    EXPECT_NEAR(sun.irradiance, info["sun"]["strength_W_per_m2"].get<float>(), 1e-4f);
    EXPECT_EQ(sun.color, glm::vec3(1.0f));

    ASSERT_EQ(s.cameras.size(), 1u);
    const auto& cam = s.cameras[0];
    const auto& ci = info["camera"];
    for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(cam.position[k], ci["position_gltf_yup"][k].get<float>(), 1e-6f);
        EXPECT_NEAR(cam.forward[k], ci["forward_gltf_yup"][k].get<float>(), 1e-6f);
        EXPECT_NEAR(cam.up[k], ci["up_gltf_yup"][k].get<float>(), 1e-6f);
    }
    EXPECT_NEAR(cam.vertical_fov, glm::radians(ci["vfov_deg"].get<float>()), 1e-5f);
    EXPECT_NEAR(cam.aspect, ci["aspect"].get<float>(), 1e-6f);
    EXPECT_NEAR(cam.znear, ci["znear"].get<float>(), 1e-7f);
    EXPECT_NEAR(cam.zfar, ci["zfar"].get<float>(), 1e-5f);

    EXPECT_EQ(s.triangle_count(), info["triangles"].get<size_t>());
    for (size_t i = 0; i < s.materials.size(); ++i) {
        const auto& albedo = info["materials"][s.materials[i].name]["albedo_linear_rgb"];
        ASSERT_FALSE(albedo.is_null()) << s.materials[i].name;
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(s.materials[i].base_color[k], albedo[k].get<float>(), 1e-6f);
        }
        EXPECT_EQ(s.materials[i].metallic, 0.0f);
    }
}

}  // namespace
