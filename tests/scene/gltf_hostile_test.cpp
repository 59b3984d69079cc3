// Files made to hurt the loader: each one ends in an eng::Error that starts with the file's path
// and names the problem (or, where the file stays usable, a warning), in bounded time and
// memory. Nothing crashes, hangs or turns into inf/NaN.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <iterator>
#include <string>

#include "engine/scene/gltf.hpp"
#include "gpu_fixture.hpp"
#include "scene_test_util.hpp"

namespace {

namespace fs = std::filesystem;
using eng::scene::LoadOptions;
using eng::scene::Scene;
using eng::test::error_of;
using eng::test::GltfWriter;
using eng::test::temp_dir;

const char* kOneNode = R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0)";

// One triangle's buffers and accessors.
GltfWriter triangle() {
    GltfWriter w;
    w.vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    return w;
}

std::string mesh_json(const std::string& primitive_extra = "") {
    return R"(,"meshes":[{"name":"tri","primitives":[{"attributes":{"POSITION":0})" +
           primitive_extra + "}]}]";
}

fs::path write_gltf(const fs::path& dir, const std::string& rest, const std::string& name = "f") {
    return triangle().write(dir, name, mesh_json() + rest + "," + kOneNode);
}

std::string load_error(const fs::path& path, const LoadOptions& options = {}) {
    return error_of([&] { eng::scene::load_gltf(path, options); });
}

// A textured triangle whose image is `image` (a JSON object).
fs::path write_textured(const fs::path& dir, const std::string& image) {
    return triangle().write(
        dir, "textured",
        mesh_json(R"(,"material":0)") +
            R"(,"materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],)"
            R"("textures":[{"source":0}],"images":[)" +
            image + "]," + kOneNode);
}

TEST(GltfHostile, DeepJsonNestingIsRefusedBeforeTinygltfRecursesOffTheStack) {
    // tinygltf 2.7 converts extras recursively: 20 000 levels used to be a segfault.
    const fs::path dir = temp_dir();
    const std::string deep = R"(,"extras":)" + std::string(20000, '[') + std::string(20000, ']');
    const fs::path gltf = triangle().write(dir, "deep", mesh_json() + deep + "," + kOneNode);
    std::string e = load_error(gltf);
    EXPECT_STARTS_WITH(e, gltf.string());
    EXPECT_CONTAINS(e, "deeper than 64 levels");
    // The same in a .glb's JSON chunk.
    const std::vector<uint8_t> glb = triangle().glb(mesh_json() + deep + "," + kOneNode);
    eng::test::write_bytes(dir / "deep.glb", glb.data(), glb.size());
    e = load_error(dir / "deep.glb");
    EXPECT_CONTAINS(e, "deeper than 64 levels");
    // Brackets inside strings are text, not nesting.
    const fs::path text = write_gltf(dir, R"(,"extras":{"note":")" + std::string(100, '[') + "\"}",
                                     "brackets_in_a_string");
    EXPECT_EQ(eng::scene::load_gltf(text).triangle_count(), 1u);
}

TEST(GltfHostile, DevicesAndFifosAreNotReadAsTheScene) {
    // /dev/zero never ends and a FIFO blocks its reader: both are refused from their type.
    std::string e = load_error("/dev/zero");
    EXPECT_STARTS_WITH(e, "/dev/zero");
    EXPECT_CONTAINS(e, "not a regular file");
    const fs::path fifo = temp_dir() / "scene.gltf";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    e = load_error(fifo);
    EXPECT_STARTS_WITH(e, fifo.string());
    EXPECT_CONTAINS(e, "not a regular file");
    e = load_error(temp_dir());
    EXPECT_CONTAINS(e, "is a directory");
}

TEST(GltfHostile, DirectoriesFifosAndDevicesAsUrisAreNotRead) {
    const fs::path dir = temp_dir();
    fs::create_directories(dir / "folder");
    ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0600), 0);
    fs::create_symlink("/dev/zero", dir / "zero");
    GltfWriter w = triangle();
    const std::string rest = mesh_json() + "," + kOneNode;
    const struct {
        const char* uri;
        const char* problem;
        bool external;
    } cases[] = {
        {"folder", "is a directory", false},
        {"pipe", "not a regular file", false},
        // A symlink out of the folder is outside it; allowed out, /dev/zero is still no file.
        {"zero", "outside the asset's folder", false},
        {"zero", "not a regular file", true},
    };
    for (const auto& c : cases) {
        for (const bool image : {false, true}) {
            fs::path gltf = dir / fmt::format("{}_{}.gltf", c.uri, image ? "image" : "buffer");
            if (image) {
                gltf = write_textured(dir, fmt::format(R"({{"uri":"{}"}})", c.uri));
            } else {
                eng::test::write_text(gltf, w.json(rest, c.uri));
            }
            LoadOptions options;
            options.allow_external_uris = c.external;
            const std::string e = load_error(gltf, options);
            EXPECT_STARTS_WITH(e, gltf.string());
            EXPECT_CONTAINS(e, fmt::format("the URI '{}'", c.uri));
            EXPECT_CONTAINS(e, c.problem);
        }
    }
}

TEST(GltfHostile, TheByteBudgetIsCheckedBeforeAnyFileIsRead) {
    const fs::path dir = temp_dir();
    GltfWriter w = triangle();
    std::vector<glm::vec3> many(1000, glm::vec3(0.0f));
    w.vec3(many);  // a 12 kB buffer
    const fs::path gltf = w.write(dir, "big", mesh_json() + "," + kOneNode);
    LoadOptions options;
    options.max_bytes = 4096;
    std::string e = load_error(gltf, options);
    EXPECT_CONTAINS(e, "the URI 'big.bin' is 12036 bytes, more than the");
    EXPECT_CONTAINS(e, "LoadOptions::max_bytes");
    options.max_bytes = 100;  // less than the .gltf itself
    e = load_error(gltf, options);
    EXPECT_STARTS_WITH(e, gltf.string());
    EXPECT_CONTAINS(e, "bytes left of the load's budget");
    options.max_bytes = 1 << 20;
    EXPECT_EQ(eng::scene::load_gltf(gltf, options).triangle_count(), 1u);
}

TEST(GltfHostile, AnImageThatWouldDecodeToGigabytesIsRefusedFromItsHeader) {
    // 45 bytes whose PNG header claims 16384 x 16384 RGBA: decoding used to take 3.2 GB and 34 s.
    const fs::path dir = temp_dir();
    std::vector<uint8_t> png{0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A};
    const auto be32 = [&](uint32_t v) {
        for (int k = 3; k >= 0; --k) png.push_back(uint8_t(v >> (8 * k)));
    };
    be32(13);
    for (char c : std::string("IHDR")) png.push_back(uint8_t(c));
    be32(16384);
    be32(16384);
    png.insert(png.end(), {8, 6, 0, 0, 0});
    be32(0);  // CRC, not checked by the header parse
    be32(0);
    for (char c : std::string("IEND")) png.push_back(uint8_t(c));
    be32(0);
    eng::test::write_bytes(dir / "huge.png", png.data(), png.size());
    const fs::path gltf = write_textured(dir, R"({"uri":"huge.png"})");
    const std::string e = load_error(gltf);
    EXPECT_STARTS_WITH(e, gltf.string());
    EXPECT_CONTAINS(e, "image 0 ('huge.png') is 16384 x 16384 pixels");
    EXPECT_CONTAINS(e, "max_image_pixels");
}

// The nodes and scene of a file: the mesh node with `mesh_node_extra` properties, and a second
// node (a light or camera) if given.
std::string nodes_json(const std::string& mesh_node_extra, const std::string& second = "") {
    if (second.empty()) {
        return fmt::format(R"("nodes":[{{"mesh":0{}}}],"scenes":[{{"nodes":[0]}}],"scene":0)",
                           mesh_node_extra);
    }
    return fmt::format(R"("nodes":[{{"mesh":0{}}},{}],"scenes":[{{"nodes":[0,1]}}],"scene":0)",
                       mesh_node_extra, second);
}

std::string sun_json(const std::string& light_properties) {
    return R"(,"extensionsUsed":["KHR_lights_punctual"],"extensions":{"KHR_lights_punctual":)"
           R"({"lights":[{"type":"directional",)" +
           light_properties + "}]}}";
}

TEST(GltfHostile, NumbersThatOverflowAFloatOrTheSceneAreErrors) {
    // Checked as doubles, these used to pass and then overflow to inf as floats.
    const fs::path dir = temp_dir();
    const std::string sun_node = R"({"extensions":{"KHR_lights_punctual":{"light":0}}})";
    const std::string camera =
        R"(,"cameras":[{"type":"perspective","perspective":{"yfov":0.5,"znear":0.1,)"
        R"("zfar":1e300}}])";
    const struct {
        std::string rest, nodes;
        const char* expected;
    } cases[] = {
        {sun_json(R"("intensity":1e300)"), nodes_json("", sun_node),
         "extensions.KHR_lights_punctual.lights[0].intensity is 1e+300, which does not fit in a "
         "32-bit float"},
        {sun_json(R"("color":[1e300,1,1])"), nodes_json("", sun_node),
         "lights[0].color[0] is 1e+300"},
        {sun_json(R"("intensity":1e30)"), nodes_json("", sun_node),
         "is more than the 100000 W/m^2 a light may have"},
        {"", nodes_json(R"(,"translation":[1e300,0,0])"), "nodes[0].translation[0] is 1e+300"},
        {"", nodes_json(R"(,"scale":[1,1e300,1])"), "nodes[0].scale[1] is 1e+300"},
        {"", nodes_json(R"(,"translation":[1e30,0,0])"),
         "beyond the 10000000 m from the origin a vertex may be"},
        {"", nodes_json(R"(,"scale":[1e20,1,1])"), "beyond the 10000000 m"},
        {camera, nodes_json("", R"({"camera":0})"), "cameras[0].perspective.zfar is 1e+300"},
    };
    for (size_t i = 0; i < std::size(cases); ++i) {
        const fs::path gltf = triangle().write(dir, fmt::format("case{}", i),
                                               mesh_json() + cases[i].rest + "," + cases[i].nodes);
        const std::string e = load_error(gltf);
        EXPECT_STARTS_WITH(e, gltf.string()) << i;
        EXPECT_CONTAINS(e, cases[i].expected) << i;
    }
}

TEST(GltfHostile, ANearPlaneTheDepthBufferCannotResolveIsRaisedWithAWarning) {
    const fs::path dir = temp_dir();
    const fs::path gltf = triangle().write(
        dir, "camera",
        mesh_json() +
            R"(,"cameras":[{"type":"perspective","perspective":{"yfov":0.5,"znear":1e-300,"zfar":100}}])"
            "," +
            nodes_json("", R"({"camera":0})"));
    const Scene s = eng::scene::load_gltf(gltf);
    ASSERT_EQ(s.cameras.size(), 1u);
    EXPECT_FLOAT_EQ(s.cameras[0].znear, 1e-4f);
    EXPECT_FLOAT_EQ(s.cameras[0].zfar, 100.0f);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_CONTAINS(s.warnings[0], "raised to 0.0001");
}

TEST(GltfHostile, UrisMayNotLeaveTheAssetsFolder) {
    const fs::path dir = temp_dir();
    fs::create_directories(dir / "asset" / "sub");
    fs::create_directories(dir / "other");
    GltfWriter w = triangle();
    eng::test::write_bytes(dir / "other" / "x.bin", w.bin.data(), w.bin.size());
    const std::string rest = mesh_json() + "," + kOneNode;
    for (const char* uri : {"../other/x.bin", "%2E%2E/other/x.bin", "sub/../../other/x.bin"}) {
        const fs::path gltf = dir / "asset" / "escape.gltf";
        eng::test::write_text(gltf, w.json(rest, uri));
        const std::string e = load_error(gltf);
        EXPECT_STARTS_WITH(e, gltf.string()) << uri;
        EXPECT_CONTAINS(e, "outside the asset's folder") << uri;
        EXPECT_CONTAINS(e, "allow_external_uris") << uri;
        LoadOptions allow;
        allow.allow_external_uris = true;
        EXPECT_EQ(eng::scene::load_gltf(gltf, allow).triangle_count(), 1u) << uri;
    }
    // An image URI naming a system file: refused, not read (it was read as an image before).
    const fs::path gltf =
        write_textured(dir / "asset", R"({"uri":"../../../../../../etc/passwd"})");
    EXPECT_CONTAINS(load_error(gltf), "outside the asset's folder");
}

TEST(GltfHostile, AUrlIsRefusedAsAUrlNotAMissingFile) {
    const fs::path dir = temp_dir();
    GltfWriter w = triangle();
    const std::string rest = mesh_json() + "," + kOneNode;
    for (const char* uri : {"http://example.com/x.bin", "file:///etc/passwd"}) {
        const fs::path gltf = dir / "url.gltf";
        eng::test::write_text(gltf, w.json(rest, uri));
        const std::string e = load_error(gltf);
        EXPECT_CONTAINS(e, std::string("the URI '") + uri + "' is a URL") << e;
        LoadOptions allow;  // not even with external files allowed
        allow.allow_external_uris = true;
        EXPECT_CONTAINS(error_of([&] { eng::scene::load_gltf(gltf, allow); }), "is a URL");
    }
}

TEST(GltfHostile, TheWorkingDirectoryIsNotSearchedForAMissingFile) {
    // tinygltf retries a URI from the working directory; the loader must not.
    const fs::path dir = temp_dir();
    fs::create_directories(dir / "asset");
    GltfWriter w = triangle();
    eng::test::write_bytes(dir / "x.bin", w.bin.data(), w.bin.size());
    const fs::path gltf = dir / "asset" / "f.gltf";
    eng::test::write_text(gltf, w.json(mesh_json() + "," + kOneNode, "x.bin"));
    const fs::path cwd = fs::current_path();
    fs::current_path(dir);
    const std::string e = load_error(gltf);
    fs::current_path(cwd);
    EXPECT_CONTAINS(e, "not found");
}

TEST(GltfHostile, IndicesThatTinygltfWouldTreatAsAbsentAreErrors) {
    const fs::path dir = temp_dir();
    const struct {
        std::string primitive_extra, rest, nodes;
        const char* expected;
    } cases[] = {
        {R"(,"indices":-2)", "", "", "meshes[0].primitives[0].indices is -2, not an index"},
        {R"(,"material":-5)", "", "", "meshes[0].primitives[0].material is -5, not an index"},
        {R"(,"material":0.5)", "", "", "meshes[0].primitives[0].material is 0.5, not an index"},
        {"", "", R"("nodes":[{"mesh":0,"camera":-2}],"scenes":[{"nodes":[0]}],"scene":0)",
         "nodes[0].camera is -2, not an index"},
        {"", "", R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":-2)",
         "scene is -2, not an index"},
        {"", "",
         R"("nodes":[{"mesh":0,"extensions":{"KHR_lights_punctual":7}}],"scenes":[{"nodes":[0]}])",
         "nodes[0].extensions.KHR_lights_punctual is a number, expected an object"},
        {R"(,"material":0)",
         R"(,"materials":[{"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1,1]}}])", "",
         "materials[0].pbrMetallicRoughness.baseColorFactor is [1,1,1,1,1], expected an array of "
         "4"},
        {R"(,"material":0)", R"(,"materials":[{"pbrMetallicRoughness":{"metallicFactor":"high"}}])",
         "", "metallicFactor is \"high\", expected a number"},
        // tinygltf would read it as OPAQUE.
        {R"(,"material":0)", R"(,"materials":[{"alphaMode":2}])", "",
         "materials[0].alphaMode is 2, expected a string"},
        {R"(,"material":0)", R"(,"materials":[{"emissiveTexture":{"index":0,"texCoord":"one"}}])",
         "", "materials[0].emissiveTexture.texCoord is \"one\", expected a number"},
    };
    for (size_t i = 0; i < std::size(cases); ++i) {
        const std::string nodes = cases[i].nodes.empty() ? kOneNode : cases[i].nodes;
        const fs::path gltf =
            triangle().write(dir, fmt::format("case{}", i),
                             mesh_json(cases[i].primitive_extra) + cases[i].rest + "," + nodes);
        const std::string e = load_error(gltf);
        EXPECT_STARTS_WITH(e, gltf.string()) << i;
        EXPECT_CONTAINS(e, cases[i].expected) << i;
    }
}

TEST(GltfHostile, ADanglingIndexInAnUnusedPartIsAWarning) {
    // Real exporters leave these (../shared's nvpro Cornell box has one): the file renders.
    const fs::path gltf = write_gltf(temp_dir(), R"(,"textures":[{"source":3}])");
    const Scene s = eng::scene::load_gltf(gltf);
    EXPECT_EQ(s.triangle_count(), 1u);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_CONTAINS(s.warnings[0], "textures[0].source is 3, but the file has 0 images");
}

TEST(GltfFuzzRegressions, EveryInputTheFuzzerKeptLoadsOrFailsWithAnError) {
    // tests/fuzz/regressions: inputs that crashed, hung or tripped a sanitizer once.
    size_t files = 0;
    for (const auto& entry : fs::directory_iterator(FUZZ_REGRESSIONS_DIR)) {
        const fs::path& path = entry.path();
        if (path.extension() != ".gltf" && path.extension() != ".glb") continue;
        ++files;
        std::ifstream in(path, std::ios::binary);
        const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
        LoadOptions fuzzing;  // tests/fuzz/gltf_fuzzer.cpp's limits
        fuzzing.max_bytes = 16u << 20;
        fuzzing.max_image_pixels = 1u << 20;
        for (const bool from_memory : {false, true}) {
            try {
                if (from_memory) {
                    eng::scene::load_gltf(bytes, path, fuzzing);
                } else {
                    eng::scene::load_gltf(path);
                }
            } catch (const eng::Error& e) {
                EXPECT_STARTS_WITH(e.what(), path.string());
            } catch (const std::exception& e) {
                ADD_FAILURE() << path << ": not an eng::Error: " << e.what();
            }
        }
    }
    EXPECT_GE(files, 1u) << "no regression inputs in " << FUZZ_REGRESSIONS_DIR;
}

}  // namespace
