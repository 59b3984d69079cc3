// Unusable glTF files each get an eng::Error that starts with the path and names the problem.
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <limits>
#include <random>

#include "engine/scene/gltf.hpp"
#include "gpu_fixture.hpp"
#include "scene_test_util.hpp"

namespace {

namespace fs = std::filesystem;
using eng::test::error_of;
using eng::test::GltfWriter;

using eng::test::temp_dir;

// One triangle; the caller may spoil any part.
struct Triangle {
    std::vector<glm::vec3> positions{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    std::vector<uint16_t> indices{0, 1, 2};
};

const std::string kMeshNodeScene =
    R"(,"meshes":[{"name":"tri","primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
    R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0)";

fs::path write_triangle(const fs::path& dir, const Triangle& t,
                        const std::string& rest = kMeshNodeScene) {
    GltfWriter w;
    w.vec3(t.positions);
    w.indices16(t.indices);
    return w.write(dir, "tri", rest);
}

std::string load_error(const fs::path& path) {
    return error_of([&] { eng::scene::load_gltf(path); });
}

TEST(GltfBroken, ValidTriangleLoads) {
    // The baseline the other tests spoil.
    const auto s = eng::scene::load_gltf(write_triangle(temp_dir(), {}));
    EXPECT_EQ(s.triangle_count(), 1u);
}

TEST(GltfBroken, MissingFile) {
    const fs::path path = temp_dir() / "nothing_here.gltf";
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "not found");
}

TEST(GltfBroken, EmptyFile) {
    const fs::path path = temp_dir() / "empty.gltf";
    eng::test::write_text(path, "");
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "empty");
}

TEST(GltfBroken, TruncatedJson) {
    const fs::path dir = temp_dir();
    const fs::path path = write_triangle(dir, {});
    std::string text;
    {
        std::ifstream in(path);
        text.assign(std::istreambuf_iterator<char>(in), {});
    }
    eng::test::write_text(path, text.substr(0, text.size() / 2));
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "invalid JSON");
    EXPECT_CONTAINS(e, "parse error");
}

TEST(GltfBroken, JsonThatIsNotAGltfDocument) {
    const fs::path dir = temp_dir();
    const std::vector<std::pair<std::string, std::string>> cases{
        {"[]", "invalid"},
        {"null", "invalid"},
        {"42", "invalid"},
        {"{}", "invalid"},
        {R"({"scenes":[]})", "asset"},
        {R"({"asset":{"version":"1.0"}})", "glTF version '1.0' is not supported"},
        {R"({"asset":{"version":"2.0"},"nodes":7})", ""},
        {"\xef\xbb\xbf", "invalid"},
    };
    for (size_t i = 0; i < cases.size(); ++i) {
        const fs::path path = dir / fmt::format("doc{}.gltf", i);
        eng::test::write_text(path, cases[i].first);
        try {
            eng::scene::load_gltf(path);
        } catch (const eng::Error& e) {
            EXPECT_STARTS_WITH(e.what(), path.string());
            EXPECT_CONTAINS(e.what(), cases[i].second);
            continue;
        }
        // Only documents that are valid glTF may load (with nothing in them).
        EXPECT_TRUE(cases[i].second.empty()) << cases[i].first << " loaded";
    }
}

TEST(GltfBroken, BinShorterThanDeclared) {
    const fs::path dir = temp_dir();
    GltfWriter w;
    w.vec3(Triangle{}.positions);
    w.indices16(Triangle{}.indices);
    const fs::path path = dir / "short.gltf";
    eng::test::write_bytes(dir / "short.bin", w.bin.data(), w.bin.size() - 10);
    eng::test::write_text(path, w.json(kMeshNodeScene, "short.bin"));
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "short.bin");
    EXPECT_CONTAINS(e, "size mismatch");
}

TEST(GltfBroken, MissingBin) {
    const fs::path dir = temp_dir();
    GltfWriter w;
    w.vec3(Triangle{}.positions);
    const fs::path path = dir / "nobin.gltf";
    eng::test::write_text(path, w.json(kMeshNodeScene, "absent.bin"));
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "absent.bin");
}

TEST(GltfBroken, BufferViewPastDeclaredBuffer) {
    // The .bin and byteLength agree, but an accessor claims more elements than its view holds.
    const fs::path dir = temp_dir();
    GltfWriter w;
    const int view = w.view(Triangle{}.positions.data(), 36);
    w.accessor(view, 5126, 4, "VEC3");  // 48 bytes from a 36-byte view
    w.indices16({0, 1, 2});
    const fs::path path = w.write(dir, "oob", kMeshNodeScene);
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "mesh 'tri' (0) primitive 0 POSITION: accessor 0 is out of bounds");
    EXPECT_CONTAINS(e, "bufferView 0 (36 bytes)");
}

TEST(GltfBroken, AccessorByteOffsetOutOfBounds) {
    const fs::path dir = temp_dir();
    GltfWriter w;
    const int view = w.view(Triangle{}.positions.data(), 36);
    w.accessor(view, 5126, 3, "VEC3", 1u << 30);
    w.indices16({0, 1, 2});
    const std::string e = load_error(w.write(dir, "offset", kMeshNodeScene));
    EXPECT_CONTAINS(e, "accessor 0 is out of bounds");
}

TEST(GltfBroken, AccessorCountOverflow) {
    // A count chosen so that stride * count wraps around 64 bits.
    const fs::path dir = temp_dir();
    GltfWriter w;
    const int view = w.view(Triangle{}.positions.data(), 36);
    w.accessor(view, 5126, (std::numeric_limits<size_t>::max() / 12) + 2, "VEC3");
    w.indices16({0, 1, 2});
    const std::string e = load_error(w.write(dir, "overflow", kMeshNodeScene));
    EXPECT_FALSE(e.empty());
}

TEST(GltfBroken, BufferViewOutsideBuffer) {
    const fs::path dir = temp_dir();
    GltfWriter w;
    w.vec3(Triangle{}.positions);
    w.indices16({0, 1, 2});
    const fs::path path = dir / "view.gltf";
    eng::test::write_bytes(dir / "view.bin", w.bin.data(), w.bin.size());
    // Declares a bufferView 1000 bytes long in a small buffer.
    std::string json = w.json(kMeshNodeScene, "view.bin");
    const std::string from = R"("byteOffset":0,"byteLength":36)";
    json.replace(json.find(from), from.size(), R"("byteOffset":0,"byteLength":1000)");
    eng::test::write_text(path, json);
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "bufferView 0");
    EXPECT_CONTAINS(e, "out of bounds of buffer 0");
}

TEST(GltfBroken, MissingBufferView) {
    const fs::path dir = temp_dir();
    GltfWriter w;
    w.accessor(7, 5126, 3, "VEC3");
    w.indices16({0, 1, 2});
    const std::string e = load_error(w.write(dir, "noview", kMeshNodeScene));
    EXPECT_CONTAINS(e, "refers to bufferView 7");
}

TEST(GltfBroken, WrongPositionComponentType) {
    const fs::path dir = temp_dir();
    GltfWriter w;
    const std::vector<uint16_t> shorts(9, 1);
    w.accessor(w.view(shorts.data(), 18), 5123, 3, "VEC3");
    w.indices16({0, 1, 2});
    const std::string e = load_error(w.write(dir, "ushort", kMeshNodeScene));
    EXPECT_CONTAINS(e, "POSITION: accessor 0 has component type UNSIGNED_SHORT");
    EXPECT_CONTAINS(e, "expected FLOAT");
}

TEST(GltfBroken, WrongPositionType) {
    const fs::path dir = temp_dir();
    GltfWriter w;
    w.accessor(w.view(Triangle{}.positions.data(), 36), 5126, 4, "VEC2");
    w.indices16({0, 1, 2});
    const std::string e = load_error(w.write(dir, "vec2", kMeshNodeScene));
    EXPECT_CONTAINS(e, "has type VEC2, expected VEC3");
}

TEST(GltfBroken, IndexOutOfRange) {
    const fs::path dir = temp_dir();
    Triangle t;
    t.indices = {0, 1, 7};
    const fs::path path = write_triangle(dir, t);
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "mesh 'tri' (0) primitive 0");
    EXPECT_CONTAINS(e, "index 7 at position 2");
    EXPECT_CONTAINS(e, "out of range");
}

TEST(GltfBroken, IndexCountNotMultipleOfThree) {
    Triangle t;
    t.indices = {0, 1, 2, 0};
    const std::string e = load_error(write_triangle(temp_dir(), t));
    EXPECT_CONTAINS(e, "not a multiple of 3");
}

TEST(GltfBroken, UnsupportedRequiredExtension) {
    const fs::path dir = temp_dir();
    const fs::path path = write_triangle(
        dir, {},
        kMeshNodeScene +
            R"(,"extensionsUsed":["KHR_draco_mesh_compression"],"extensionsRequired":["KHR_draco_mesh_compression"])");
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "'KHR_draco_mesh_compression'");
    EXPECT_CONTAINS(e, "not supported");
}

TEST(GltfBroken, LightsPunctualRequiredIsFine) {
    const auto s = eng::scene::load_gltf(write_triangle(
        temp_dir(), {},
        kMeshNodeScene +
            R"(,"extensionsUsed":["KHR_lights_punctual"],"extensionsRequired":["KHR_lights_punctual"])"));
    EXPECT_EQ(s.triangle_count(), 1u);
}

TEST(GltfBroken, NanPosition) {
    const fs::path dir = temp_dir();
    Triangle t;
    t.positions[1].y = std::numeric_limits<float>::quiet_NaN();
    const fs::path path = write_triangle(dir, t);
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "mesh 'tri' (0) primitive 0: POSITION (accessor 0) element 1");
    EXPECT_CONTAINS(e, "not finite");
}

TEST(GltfBroken, InfinitePosition) {
    Triangle t;
    t.positions[2].x = std::numeric_limits<float>::infinity();
    const std::string e = load_error(write_triangle(temp_dir(), t));
    EXPECT_CONTAINS(e, "element 2 is not finite");
}

TEST(GltfBroken, NodeCycle) {
    const std::string rest =
        R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
        R"("nodes":[{"mesh":0,"children":[1]},{"children":[0]}],"scenes":[{"nodes":[0]}])";
    const std::string e = load_error(write_triangle(temp_dir(), {}, rest));
    EXPECT_CONTAINS(e, "node 0 is reached more than once");
}

TEST(GltfBroken, MissingChildNode) {
    const std::string rest =
        R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
        R"("nodes":[{"mesh":0,"children":[5]}],"scenes":[{"nodes":[0]}])";
    const std::string e = load_error(write_triangle(temp_dir(), {}, rest));
    EXPECT_CONTAINS(e, "node 0 has child 5");
}

TEST(GltfBroken, MissingMaterial) {
    const std::string rest =
        R"(,"meshes":[{"name":"tri","primitives":[{"attributes":{"POSITION":0},"indices":1,"material":3}]}],)"
        R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}])";
    const std::string e = load_error(write_triangle(temp_dir(), {}, rest));
    EXPECT_CONTAINS(e, "mesh 'tri' (0) primitive 0 refers to material 3");
}

TEST(GltfBroken, NoPosition) {
    const std::string rest =
        R"(,"meshes":[{"name":"tri","primitives":[{"attributes":{},"indices":1}]}],)"
        R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}])";
    const std::string e = load_error(write_triangle(temp_dir(), {}, rest));
    EXPECT_CONTAINS(e, "has no POSITION attribute");
}

TEST(GltfBroken, BadDefaultScene) {
    const std::string rest =
        R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
        R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":4)";
    const std::string e = load_error(write_triangle(temp_dir(), {}, rest));
    EXPECT_CONTAINS(e, "default scene 4 does not exist");
}

TEST(GltfBroken, GlbBadMagic) {
    const fs::path dir = temp_dir();
    GltfWriter w;
    w.vec3(Triangle{}.positions);
    w.indices16({0, 1, 2});
    std::vector<uint8_t> glb = w.glb(kMeshNodeScene);
    glb[0] = 'X';
    const fs::path path = dir / "bad.glb";
    eng::test::write_bytes(path, glb.data(), glb.size());
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "magic");
}

TEST(GltfBroken, GlbBadVersion) {
    GltfWriter w;
    w.vec3(Triangle{}.positions);
    w.indices16({0, 1, 2});
    std::vector<uint8_t> glb = w.glb(kMeshNodeScene);
    glb[4] = 1;
    const fs::path path = temp_dir() / "v1.glb";
    eng::test::write_bytes(path, glb.data(), glb.size());
    const std::string e = load_error(path);
    EXPECT_CONTAINS(e, "GLB container version 1 is not supported");
}

TEST(GltfBroken, GlbTooShortForHeader) {
    const fs::path path = temp_dir() / "tiny.glb";
    eng::test::write_text(path, "glTF");
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "truncated .glb");
}

TEST(GltfBroken, GlbTruncatedFile) {
    const fs::path dir = temp_dir();
    GltfWriter w;
    w.vec3(Triangle{}.positions);
    w.indices16({0, 1, 2});
    std::vector<uint8_t> glb = w.glb(kMeshNodeScene);
    glb.resize(glb.size() - 20);
    const fs::path path = dir / "cut.glb";
    eng::test::write_bytes(path, glb.data(), glb.size());
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "truncated .glb: the header declares");
}

TEST(GltfBroken, GlbChunkPastEnd) {
    // Header length consistent with the file, but the BIN chunk claims more bytes than remain.
    const fs::path dir = temp_dir();
    GltfWriter w;
    w.vec3(Triangle{}.positions);
    w.indices16({0, 1, 2});
    std::vector<uint8_t> glb = w.glb(kMeshNodeScene);
    uint32_t json_length = 0;
    std::memcpy(&json_length, glb.data() + 12, 4);
    const size_t bin_header = 20 + json_length;
    const uint32_t huge = 4096;
    std::memcpy(glb.data() + bin_header, &huge, 4);
    const fs::path path = dir / "chunk.glb";
    eng::test::write_bytes(path, glb.data(), glb.size());
    const std::string e = load_error(path);
    EXPECT_STARTS_WITH(e, path.string());
    EXPECT_CONTAINS(e, "BIN chunk");
    EXPECT_CONTAINS(e, "past the end");
}

TEST(GltfBroken, GlbJsonChunkPastEnd) {
    GltfWriter w;
    w.vec3(Triangle{}.positions);
    std::vector<uint8_t> glb = w.glb(kMeshNodeScene);
    const uint32_t huge = 1u << 20;
    std::memcpy(glb.data() + 12, &huge, 4);
    const fs::path path = temp_dir() / "json.glb";
    eng::test::write_bytes(path, glb.data(), glb.size());
    const std::string e = load_error(path);
    EXPECT_CONTAINS(e, "JSON chunk");
}

TEST(GltfBroken, EveryTruncationOfAGlbFailsCleanly) {
    // No prefix of a valid file may crash or read past its end (run under sanitizers to see
    // the latter); each either loads or throws eng::Error.
    GltfWriter w;
    w.vec3(Triangle{}.positions);
    w.indices16({0, 1, 2});
    const std::vector<uint8_t> glb = w.glb(kMeshNodeScene);
    const fs::path path = temp_dir() / "prefix.glb";
    for (size_t n = 0; n < glb.size(); ++n) {
        eng::test::write_bytes(path, glb.data(), n);
        try {
            eng::scene::load_gltf(path);
        } catch (const eng::Error& e) {
            EXPECT_STARTS_WITH(e.what(), path.string());
        }
    }
}

// A file that uses most of what the loader reads, for the corruption tests.
GltfWriter rich_file(std::string& rest) {
    GltfWriter w;
    w.vec3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
    w.vec3(std::vector<glm::vec3>(4, {0, 0, 1}));
    const std::vector<glm::vec2> uv{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    w.accessor(w.view(uv.data(), uv.size() * 8), 5126, 4, "VEC2");
    w.indices16({0, 1, 2, 0, 2, 3});
    rest =
        R"(,"extensionsUsed":["KHR_lights_punctual"],)"
        R"("extensions":{"KHR_lights_punctual":{"lights":[{"type":"directional","intensity":683}]}},)"
        R"("meshes":[{"name":"m","primitives":[{"attributes":{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2},"indices":3,"material":0},)"
        R"({"attributes":{"POSITION":0},"mode":5}]}],)"
        R"("materials":[{"pbrMetallicRoughness":{"baseColorFactor":[1,0.5,0.25,1]}}],)"
        R"("cameras":[{"type":"perspective","perspective":{"yfov":0.8,"znear":0.1}}],)"
        R"("nodes":[{"mesh":0,"children":[1,2]},{"camera":0,"translation":[0,1,2]},)"
        R"({"mesh":0,"rotation":[0,0,0,1],"scale":[1,2,3],"extensions":{"KHR_lights_punctual":{"light":0}}}],)"
        R"("scenes":[{"nodes":[0]}],"scene":0)";
    return w;
}

// Loads or throws eng::Error starting with the path; anything else (a crash, another exception)
// fails the test.
void expect_clean_outcome(const fs::path& path) {
    try {
        const auto s = eng::scene::load_gltf(path);
        for (uint32_t i : s.indices) ASSERT_LT(i, s.vertices.size());
    } catch (const eng::Error& e) {
        EXPECT_STARTS_WITH(e.what(), path.string());
    }
}

TEST(GltfBroken, RandomDigitChangesInJsonFailCleanly) {
    // Changing digits keeps the JSON valid but moves indices, counts, offsets and lengths.
    std::string rest;
    const GltfWriter w = rich_file(rest);
    const fs::path dir = temp_dir();
    const std::string json = w.json(rest, "rich.bin");
    eng::test::write_bytes(dir / "rich.bin", w.bin.data(), w.bin.size());
    std::vector<size_t> digits;
    for (size_t i = 0; i < json.size(); ++i) {
        if (std::isdigit(static_cast<unsigned char>(json[i]))) digits.push_back(i);
    }
    std::mt19937 rng(20240611);
    const fs::path path = dir / "rich.gltf";
    eng::test::write_text(path, json);
    ASSERT_NO_THROW(eng::scene::load_gltf(path));
    for (int iteration = 0; iteration < 400; ++iteration) {
        std::string mutated = json;
        const int changes = 1 + int(rng() % 3);
        for (int c = 0; c < changes; ++c) {
            mutated[digits[rng() % digits.size()]] = char('0' + rng() % 10);
        }
        eng::test::write_text(path, mutated);
        expect_clean_outcome(path);
    }
}

TEST(GltfBroken, RandomByteChangesInGlbFailCleanly) {
    std::string rest;
    const GltfWriter w = rich_file(rest);
    const std::vector<uint8_t> glb = w.glb(rest);
    const fs::path path = temp_dir() / "rich.glb";
    std::mt19937 rng(7);
    for (int iteration = 0; iteration < 400; ++iteration) {
        std::vector<uint8_t> mutated = glb;
        const int changes = 1 + int(rng() % 4);
        for (int c = 0; c < changes; ++c) {
            // Half in the headers and the BIN chunk, where single bytes matter most.
            const size_t at = (rng() % 2) ? rng() % 24 : mutated.size() - 1 - rng() % w.bin.size();
            mutated[at] = uint8_t(rng());
        }
        eng::test::write_bytes(path, mutated.data(), mutated.size());
        expect_clean_outcome(path);
    }
}

TEST(GltfBroken, MissingTextureImageFallsBackToFactor) {
    const std::string rest =
        R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0}]}],)"
        R"("materials":[{"name":"painted","pbrMetallicRoughness":{"baseColorFactor":[0.5,0.25,1,1],)"
        R"("baseColorTexture":{"index":0}}}],"textures":[{"source":0}],)"
        R"("images":[{"uri":"gone.png"}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}])";
    const auto s = eng::scene::load_gltf(write_triangle(temp_dir(), {}, rest));
    ASSERT_EQ(s.materials.size(), 1u);
    EXPECT_EQ(s.materials[0].base_color_texture, -1);
    EXPECT_EQ(s.materials[0].base_color, glm::vec4(0.5f, 0.25f, 1.0f, 1.0f));
    EXPECT_TRUE(s.textures.empty());
    bool warned = false;
    for (const auto& w : s.warnings) {
        warned |= w.find("material 'painted'") != std::string::npos &&
                  w.find("gone.png") != std::string::npos;
    }
    EXPECT_TRUE(warned) << "expected a warning naming the material and the image";
}

TEST(GltfBroken, TextureIndexOutOfRange) {
    const std::string rest =
        R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0}]}],)"
        R"("materials":[{"name":"m","pbrMetallicRoughness":{"baseColorTexture":{"index":2}}}],)"
        R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}])";
    const std::string e = load_error(write_triangle(temp_dir(), {}, rest));
    EXPECT_CONTAINS(e, "material 'm' (0): baseColorTexture refers to texture 2");
}

}  // namespace

// Out of glTF's ranges, a material would create light (a base colour above 1) or render wrong
// without a word; each is refused with the material and the field named.
TEST(GltfBroken, MaterialFactorsOutOfRange) {
    const std::string scene =
        R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0}]}],)"
        R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0,"materials":[{"name":"m",)";
    const struct {
        const char* material;
        const char* expected;
    } cases[] = {
        {R"("pbrMetallicRoughness":{"baseColorFactor":[100,-5,1,1]}}])", "baseColorFactor"},
        {R"("pbrMetallicRoughness":{"baseColorFactor":[2,2,2,1]}}])", "not in [0, 1]"},
        {R"("pbrMetallicRoughness":{"baseColorFactor":[0.5,0.5,0.5,1.5]}}])", "baseColorFactor"},
        {R"("pbrMetallicRoughness":{"metallicFactor":-3}}])", "metallicFactor -3"},
        {R"("pbrMetallicRoughness":{"roughnessFactor":1.5}}])", "roughnessFactor 1.5"},
        {R"("alphaMode":"WHATEVER"}])", "alphaMode 'WHATEVER'"},
        {R"("emissiveFactor":[1e30,0,0]}])", "emissiveFactor"},
        {R"("emissiveFactor":[-1,0,0]}])", "emissiveFactor"},
    };
    for (const auto& c : cases) {
        const fs::path path = write_triangle(temp_dir(), {}, scene + c.material);
        const std::string e = load_error(path);
        EXPECT_CONTAINS(e, "material 'm'");
        EXPECT_CONTAINS(e, c.expected);
    }
    // An emissiveFactor above 1 is radiance as written (nvpro's Cornell box has 3).
    const fs::path bright = write_triangle(temp_dir(), {}, scene + R"("emissiveFactor":[3,3,3]}])");
    EXPECT_EQ(eng::scene::load_gltf(bright).materials.at(0).emissive, glm::vec3(3.0f));
    // Alpha is not drawn: a cut-out or glass material renders solid, with a warning.
    for (const char* mode : {"MASK", "BLEND"}) {
        const fs::path cutout =
            write_triangle(temp_dir(), {}, scene + fmt::format(R"("alphaMode":"{}"}}])", mode));
        const eng::scene::Scene s = eng::scene::load_gltf(cutout);
        ASSERT_EQ(s.warnings.size(), 1u) << mode;
        EXPECT_CONTAINS(s.warnings[0], fmt::format("alphaMode {} is drawn OPAQUE", mode));
    }
}

// A scene that collapses to nothing in world space would render black without a word.
TEST(GltfBroken, ASceneWithoutExtentOrAreaIsRefused) {
    const std::string mesh =
        R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
        R"("scenes":[{"nodes":[0]}],"scene":0,)";
    const std::string zero_scale = load_error(
        write_triangle(temp_dir(), {}, mesh + R"("nodes":[{"mesh":0,"scale":[0,0,0]}])"));
    EXPECT_CONTAINS(zero_scale, "m across once its nodes' transforms are applied");
    Triangle tiny;
    for (glm::vec3& p : tiny.positions) p *= 1e-30f;
    EXPECT_CONTAINS(load_error(write_triangle(temp_dir(), tiny)), "m across");
    Triangle line;
    line.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
    EXPECT_CONTAINS(load_error(write_triangle(temp_dir(), line)), "zero area");
}
