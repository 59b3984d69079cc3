// Hand-written valid glTF files: the loader's output matches what the file describes.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/image/image.hpp"
#include "engine/image/image_files.hpp"
#include "engine/scene/gltf.hpp"
#include "engine/util/error.hpp"
#include "gpu_fixture.hpp"
#include "scene_test_util.hpp"

namespace {

namespace fs = std::filesystem;
using eng::scene::Scene;
using eng::test::GltfWriter;

using eng::test::temp_dir;

void expect_vec3_near(glm::vec3 actual, glm::vec3 expected, float tolerance = 1e-5f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance);
    EXPECT_NEAR(actual.y, expected.y, tolerance);
    EXPECT_NEAR(actual.z, expected.z, tolerance);
}

const char* kOneNode = R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0)";

TEST(GltfValid, NonIndexedMesh) {
    GltfWriter w;
    // Two triangles in the XY plane, counter-clockwise seen from +Z.
    w.vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
    w.vec3(std::vector<glm::vec3>(6, {0, 0, 1}));
    const Scene s = eng::scene::load_gltf(w.write(
        temp_dir(), "flat",
        std::string(
            R"(,"meshes":[{"name":"quad","primitives":[{"attributes":{"POSITION":0,"NORMAL":1}}]}],)") +
            kOneNode));
    ASSERT_EQ(s.indices.size(), 6u);
    for (uint32_t i = 0; i < 6; ++i) EXPECT_EQ(s.indices[i], i);
    ASSERT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.meshes[0].name, "quad");
    EXPECT_EQ(s.meshes[0].primitives, 1u);
    ASSERT_EQ(s.draws.size(), 1u);
    EXPECT_EQ(s.draws[0].index_count, 6u);
    // No material: a white default is appended.
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].base_color, glm::vec4(1.0f));
    EXPECT_EQ(s.draws[0].material, 0u);
    EXPECT_EQ(s.name, "flat");
    EXPECT_EQ(s.node_count, 1u);
    eng::test::expect_valid_geometry(s, true);
}

TEST(GltfValid, MissingNormalsAreComputedSmoothAndOutward) {
    // A square pyramid (apex up, no base) without normals: computed normals are unit and point
    // out of the pyramid, and the shared apex gets the average (straight up).
    GltfWriter w;
    w.vec3({{0, 1, 0}, {-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}});
    w.indices16({0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 1});
    const Scene s = eng::scene::load_gltf(w.write(
        temp_dir(), "pyramid",
        std::string(R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)") +
            kOneNode));
    ASSERT_EQ(s.vertices.size(), 5u);
    const glm::vec3 centroid(0.0f, 0.25f, 0.0f);
    for (const auto& v : s.vertices) {
        EXPECT_NEAR(glm::length(v.normal), 1.0f, 1e-5f);
        EXPECT_GT(glm::dot(v.normal, v.position - centroid), 0.0f);
    }
    expect_vec3_near(s.vertices[0].normal, {0, 1, 0});
    // A base corner touches two faces: the normalised sum of their normals.
    const glm::vec3 f1 = glm::normalize(glm::vec3(-1, 1, 0)),
                    f2 = glm::normalize(glm::vec3(0, 1, 1));
    expect_vec3_near(s.vertices[2].normal, glm::normalize(f1 + f2));
    eng::test::expect_valid_geometry(s, true);
}

TEST(GltfValid, NodeHierarchyIsBakedIntoWorldSpace) {
    GltfWriter w;
    w.vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    w.vec3(std::vector<glm::vec3>(3, {0, 0, 1}));
    w.indices16({0, 1, 2});
    // parent: translate (10, 0, 0), rotate +90 degrees about Y; child: translate (0, 0, -2),
    // scale 2; a second child placed by a matrix (translation (0, 5, 0)).
    const float h = std::sqrt(0.5f);
    const std::string rest = fmt::format(
        R"(,"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1}},"indices":2}}]}}],)"
        R"("nodes":[{{"translation":[10,0,0],"rotation":[0,{},0,{}],"children":[1,2]}},)"
        R"({{"mesh":0,"translation":[0,0,-2],"scale":[2,2,2]}},)"
        R"({{"mesh":0,"matrix":[1,0,0,0, 0,1,0,0, 0,0,1,0, 0,5,0,1]}}],)"
        R"("scenes":[{{"nodes":[0]}}])",
        h, h);
    const Scene s = eng::scene::load_gltf(w.write(temp_dir(), "tree", rest));
    EXPECT_EQ(s.node_count, 3u);
    ASSERT_EQ(s.vertices.size(), 6u);
    ASSERT_EQ(s.draws.size(), 2u);
    // R_y(90): (x, y, z) -> (z, y, -x).
    expect_vec3_near(s.vertices[0].position, {8, 0, 0});
    expect_vec3_near(s.vertices[1].position, {8, 0, -2});
    expect_vec3_near(s.vertices[2].position, {8, 2, 0});
    expect_vec3_near(s.vertices[0].normal, {1, 0, 0});
    expect_vec3_near(s.vertices[3].position, {10, 5, 0});
    expect_vec3_near(s.vertices[4].position, {10, 5, -1});
    expect_vec3_near(s.vertices[5].position, {10, 6, 0});
    expect_vec3_near(s.vertices[3].normal, {1, 0, 0});
    eng::test::expect_valid_geometry(s, true);
}

TEST(GltfValid, NonUniformScaleUsesInverseTransposeForNormals) {
    GltfWriter w;
    // A triangle in the plane x + y + z = 1, counter-clockwise seen from (1, 1, 1).
    w.vec3({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
    const glm::vec3 n = glm::normalize(glm::vec3(1, 1, 1));
    w.vec3(std::vector<glm::vec3>(3, n));
    w.indices16({0, 1, 2});
    const std::string rest =
        R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1},"indices":2}]}],)"
        R"("nodes":[{"mesh":0,"scale":[4,1,1]}],"scenes":[{"nodes":[0]}])";
    const Scene s = eng::scene::load_gltf(w.write(temp_dir(), "scaled", rest));
    // The plane x/4 + y + z = 1 has normal (1/4, 1, 1).
    expect_vec3_near(s.vertices[0].normal, glm::normalize(glm::vec3(0.25f, 1, 1)));
    eng::test::expect_valid_geometry(s, true);
}

TEST(GltfValid, MirroringFlipsWinding) {
    GltfWriter w;
    w.vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    w.vec3(std::vector<glm::vec3>(3, {0, 0, 1}));
    w.indices16({0, 1, 2});
    const std::string rest =
        R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1},"indices":2}]}],)"
        R"("nodes":[{"mesh":0,"scale":[-1,1,1]}],"scenes":[{"nodes":[0]}])";
    const Scene s = eng::scene::load_gltf(w.write(temp_dir(), "mirror", rest));
    expect_vec3_near(s.vertices[1].position, {-1, 0, 0});
    expect_vec3_near(s.vertices[0].normal, {0, 0, 1});
    eng::test::expect_valid_geometry(s, true);  // the flipped order still faces +Z
}

TEST(GltfValid, GlbWrittenByTheTest) {
    GltfWriter w;
    w.vec3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
    w.indices32({0, 1, 2, 0, 2, 3});
    const std::string rest =
        std::string(
            R"(,"meshes":[{"name":"square","primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0}]}],)"
            R"("materials":[{"name":"orange","pbrMetallicRoughness":{"baseColorFactor":[1,0.5,0,1],"metallicFactor":0.25,"roughnessFactor":0.75},"emissiveFactor":[0.1,0.2,0.3]}],)") +
        kOneNode;
    const std::vector<uint8_t> glb = w.glb(rest);
    const fs::path path = temp_dir() / "square.glb";
    eng::test::write_bytes(path, glb.data(), glb.size());
    const Scene s = eng::scene::load_gltf(path);
    EXPECT_EQ(s.name, "square");
    EXPECT_EQ(s.triangle_count(), 2u);
    ASSERT_EQ(s.materials.size(), 1u);
    const auto& m = s.materials[0];
    EXPECT_EQ(m.name, "orange");
    EXPECT_EQ(m.base_color, glm::vec4(1.0f, 0.5f, 0.0f, 1.0f));
    EXPECT_FLOAT_EQ(m.metallic, 0.25f);
    EXPECT_FLOAT_EQ(m.roughness, 0.75f);
    expect_vec3_near(m.emissive, {0.1f, 0.2f, 0.3f});
    for (const auto& v : s.vertices) expect_vec3_near(v.normal, {0, 0, 1});
    eng::test::expect_valid_geometry(s, true);
}

TEST(GltfValid, DiffuseTransmissionIsLoadedAndItsTexturesAreReportedNotLoaded) {
    const auto load = [](const std::string& extension) {
        GltfWriter w;
        w.vec3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}});
        w.indices32({0, 1, 2});
        const std::string rest =
            std::string(
                R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0}]}],)"
                R"("materials":[{"name":"sheer","extensions":{"KHR_materials_diffuse_transmission":)") +
            extension + "}}]," + kOneNode;
        const std::vector<uint8_t> glb = w.glb(rest);
        const fs::path path = temp_dir() / "sheer.glb";
        eng::test::write_bytes(path, glb.data(), glb.size());
        return eng::scene::load_gltf(path);
    };
    const Scene s =
        load(R"({"diffuseTransmissionFactor":0.6,"diffuseTransmissionColorFactor":[1,0.5,0.25]})");
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_FLOAT_EQ(s.materials[0].transmission, 0.6f);
    expect_vec3_near(s.materials[0].transmission_color, {1.0f, 0.5f, 0.25f});
    EXPECT_TRUE(s.warnings.empty());
    // The extension's defaults: nothing passes, white.
    const Scene none = load("{}");
    EXPECT_EQ(none.materials[0].transmission, 0.0f);
    EXPECT_EQ(none.materials[0].transmission_color, glm::vec3(1.0f));
    const Scene textured =
        load(R"({"diffuseTransmissionFactor":0.5,"diffuseTransmissionTexture":{"index":0}})");
    EXPECT_FLOAT_EQ(textured.materials[0].transmission, 0.5f);
    ASSERT_EQ(textured.warnings.size(), 1u);
    EXPECT_NE(textured.warnings[0].find("diffuseTransmissionTexture"), std::string::npos)
        << textured.warnings[0];
    for (const char* bad :
         {R"({"diffuseTransmissionFactor":1.5})", R"({"diffuseTransmissionFactor":"half"})",
          R"({"diffuseTransmissionColorFactor":[1,2,0]})",
          R"({"diffuseTransmissionColorFactor":[1,0]})"}) {
        try {
            load(bad);
            ADD_FAILURE() << "accepted " << bad;
        } catch (const eng::Error& e) {
            EXPECT_NE(std::string(e.what()).find("diffuseTransmission"), std::string::npos)
                << e.what();
        }
    }
}

TEST(GltfValid, StripsAndFansBecomeTriangleLists) {
    GltfWriter w;
    w.vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}});
    w.vec3(std::vector<glm::vec3>(5, {0, 0, 1}));
    w.vec3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
    w.vec3(std::vector<glm::vec3>(4, {0, 0, 1}));
    const std::string rest =
        std::string(
            R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1},"mode":5},)"
            R"({"attributes":{"POSITION":2,"NORMAL":3},"mode":6}]}],)") +
        kOneNode;
    const Scene s = eng::scene::load_gltf(w.write(temp_dir(), "strips", rest));
    ASSERT_EQ(s.draws.size(), 2u);
    EXPECT_EQ(s.draws[0].index_count, 9u);  // 5-vertex strip: 3 triangles
    EXPECT_EQ(s.draws[1].index_count, 6u);  // 4-vertex fan: 2 triangles
    eng::test::expect_valid_geometry(s, true);
}

TEST(GltfValid, LinesAreSkippedWithAWarning) {
    GltfWriter w;
    w.vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    const std::string rest =
        std::string(R"(,"meshes":[{"name":"wire","primitives":[{"attributes":{"POSITION":0},)"
                    R"("mode":1},{"attributes":{"POSITION":0}}]}],)") +
        kOneNode;
    const Scene s = eng::scene::load_gltf(w.write(temp_dir(), "lines", rest));
    EXPECT_EQ(s.draws.size(), 1u);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_CONTAINS(s.warnings[0], "mesh 'wire' (0) primitive 0");
    EXPECT_CONTAINS(s.warnings[0], "points or lines");
}

TEST(GltfValid, AFileOfOnlyLinesIsAnErrorThatSaysWhy) {
    GltfWriter w;
    w.vec3({{0, 0, 0}, {1, 0, 0}});
    const std::string rest =
        std::string(
            R"(,"meshes":[{"name":"wire","primitives":[{"attributes":{"POSITION":0},"mode":1}]}],)") +
        kOneNode;
    const fs::path path = w.write(temp_dir(), "lines", rest);
    const std::string e = eng::test::error_of([&] { eng::scene::load_gltf(path); });
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "no triangles");
    EXPECT_CONTAINS(e, "mesh 'wire' (0) primitive 0: mode 1 (points or lines) is not supported");
}

TEST(GltfValid, LightsAndCameras) {
    GltfWriter w;
    w.vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    const float h = std::sqrt(0.5f);
    // The sun node is rotated -90 degrees about X, so its -Z axis points down.
    const std::string rest = fmt::format(
        R"(,"extensionsUsed":["KHR_lights_punctual"],"extensionsRequired":["KHR_lights_punctual"],)"
        R"("extensions":{{"KHR_lights_punctual":{{"lights":[)"
        R"({{"type":"directional","name":"sun","color":[1,0.5,0.25],"intensity":1366}},)"
        R"({{"type":"point","name":"bulb","intensity":10}},)"
        R"({{"type":"spot","name":"torch","spot":{{"outerConeAngle":0.5}}}},)"
        R"({{"type":"directional","name":"hot","color":[2,1,0],"intensity":683}}]}}}},)"
        R"("meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}}}}]}}],)"
        R"("cameras":[{{"type":"perspective","name":"eye","perspective":{{"yfov":0.8,"aspectRatio":1.5,"znear":0.1,"zfar":50}}}},)"
        R"({{"type":"orthographic","orthographic":{{"xmag":1,"ymag":1,"znear":0.1,"zfar":10}}}}],)"
        R"("nodes":[{{"mesh":0}},{{"rotation":[{},0,0,{}],"extensions":{{"KHR_lights_punctual":{{"light":0}}}}}},)"
        R"({{"extensions":{{"KHR_lights_punctual":{{"light":1}}}}}},{{"extensions":{{"KHR_lights_punctual":{{"light":2}}}}}},)"
        R"({{"extensions":{{"KHR_lights_punctual":{{"light":3}}}}}},)"
        R"({{"camera":0,"translation":[1,2,3]}},{{"camera":1}}],)"
        R"("scenes":[{{"nodes":[0,1,2,3,4,5,6]}}])",
        -h, h);
    const Scene s = eng::scene::load_gltf(w.write(temp_dir(), "lit", rest));
    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[0].name, "sun");
    expect_vec3_near(s.lights[0].direction, {0, -1, 0});
    EXPECT_NEAR(s.lights[0].irradiance, 2.0f, 1e-6f);
    expect_vec3_near(s.lights[0].color, {1, 0.5f, 0.25f});
    // A colour above 1 is normalised and its peak moved into the irradiance.
    EXPECT_NEAR(s.lights[1].irradiance, 2.0f, 1e-6f);
    expect_vec3_near(s.lights[1].color, {1, 0.5f, 0});
    expect_vec3_near(s.lights[1].direction, {0, 0, -1});

    int point = 0, spot = 0, ortho = 0;
    for (const auto& warning : s.warnings) {
        point += warning.find("'bulb'") != std::string::npos;
        spot += warning.find("'torch'") != std::string::npos;
        ortho += warning.find("orthographic") != std::string::npos;
    }
    EXPECT_EQ(point, 1);
    EXPECT_EQ(spot, 1);
    EXPECT_EQ(ortho, 1);

    ASSERT_EQ(s.cameras.size(), 1u);
    const auto& c = s.cameras[0];
    EXPECT_EQ(c.name, "eye");
    expect_vec3_near(c.position, {1, 2, 3});
    expect_vec3_near(c.forward, {0, 0, -1});
    expect_vec3_near(c.up, {0, 1, 0});
    EXPECT_FLOAT_EQ(c.vertical_fov, 0.8f);
    EXPECT_FLOAT_EQ(c.aspect, 1.5f);
    EXPECT_FLOAT_EQ(c.znear, 0.1f);
    EXPECT_FLOAT_EQ(c.zfar, 50.0f);
    EXPECT_EQ(s.node_count, 7u);
}

// A triangle with uvs (TEXCOORD_0, and TEXCOORD_1 the same) whose primitive uses material 0 of
// `materials`, and one texture of `image` (written as tex.png).
fs::path textured_triangle(const fs::path& dir, const std::string& name,
                           const eng::img::Image& image, const std::string& materials) {
    eng::img::write_png(dir / "tex.png", image);
    GltfWriter w;
    w.vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    const std::vector<glm::vec2> uv{{0, 0}, {1, 0}, {0, 1}};
    w.accessor(w.view(uv.data(), uv.size() * 8), 5126, 3, "VEC2");
    const std::string rest =
        std::string(R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1,)"
                    R"("TEXCOORD_1":1},"material":0}]}],"materials":)") +
        materials + R"(,"textures":[{"source":0}],"images":[{"uri":"tex.png"}],)" + kOneNode;
    return w.write(dir, name, rest);
}

TEST(GltfValid, BaseColorTextureIsDecodedToRgba8) {
    eng::img::Image image(2, 1);
    image.at(0, 0)[0] = 1.0f;  // red
    image.at(0, 0)[3] = 1.0f;
    image.at(1, 0)[2] = 1.0f;  // blue, half transparent
    image.at(1, 0)[3] = 0.5f;
    const Scene s = eng::scene::load_gltf(
        textured_triangle(temp_dir(), "textured", image,
                          R"([{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}])"));
    ASSERT_EQ(s.textures.size(), 1u);
    const auto& t = s.textures[0];
    EXPECT_EQ(t.width, 2u);
    EXPECT_EQ(t.height, 1u);
    EXPECT_TRUE(t.srgb);
    ASSERT_EQ(t.rgba8.size(), 8u);
    EXPECT_EQ(std::vector<uint8_t>(t.rgba8.begin(), t.rgba8.end()),
              (std::vector<uint8_t>{255, 0, 0, 255, 0, 0, 255, 128}));
    EXPECT_EQ(s.materials[0].base_color_texture, 0);
    EXPECT_EQ(s.vertices[1].uv, glm::vec2(1, 0));
    EXPECT_TRUE(s.warnings.empty());
}

TEST(GltfValid, AnEmissiveTextureMultipliesTheFactorAndSharesTheBaseColoursImage) {
    eng::img::Image image(1, 1);
    image.at(0, 0)[0] = 1.0f;
    image.at(0, 0)[1] = 0.5f;
    image.at(0, 0)[3] = 1.0f;
    const Scene s = eng::scene::load_gltf(textured_triangle(
        temp_dir(), "glowing", image,
        R"([{"emissiveFactor":[2,2,2],"emissiveTexture":{"index":0,"texCoord":1},)"
        R"("pbrMetallicRoughness":{"baseColorTexture":{"index":0}}},)"
        R"({"emissiveTexture":{"index":0}}])"));
    ASSERT_EQ(s.textures.size(), 1u);  // one image, decoded once for both slots
    EXPECT_EQ(s.materials[0].emissive, glm::vec3(2.0f));
    EXPECT_EQ(s.materials[0].emissive_texture, 0);
    EXPECT_EQ(s.materials[0].base_color_texture, 0);
    // Without a factor nothing emits, whatever the texture.
    EXPECT_EQ(s.materials[1].emissive_texture, -1);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("emissiveTexture uses TEXCOORD_1"), std::string::npos)
        << s.warnings[0];
}

TEST(GltfValid, NoScenesUsesRootNodes) {
    GltfWriter w;
    w.vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    const std::string rest = R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
                             R"("nodes":[{"children":[1]},{"mesh":0},{"mesh":0}])";
    const Scene s = eng::scene::load_gltf(w.write(temp_dir(), "rootless", rest));
    EXPECT_EQ(s.node_count, 3u);
    EXPECT_EQ(s.draws.size(), 2u);
}

}  // namespace
