// The sample scenes app end to end: the headless main job writes its images and prints node
// timings; the windowed mode presents non-black frames under a virtual X server.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "../scene/scene_test_util.hpp"
#include "engine/image/image.hpp"
#include "engine/image/image_files.hpp"
#include "gpu_fixture.hpp"

namespace eng::test {
namespace {

struct ProcessResult {
    int status = -1;
    std::string output;
};

ProcessResult run_command(const std::string& command) {
    ProcessResult r;
    std::FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
    if (!pipe) return r;
    std::array<char, 4096> buffer{};
    while (std::fgets(buffer.data(), int(buffer.size()), pipe)) r.output += buffer.data();
    const int status = ::pclose(pipe);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

// Expects `output` to hold every one of `texts`.
void expect_all(const ProcessResult& r, const std::vector<std::string>& texts,
                const std::string& what) {
    for (const std::string& text : texts) {
        EXPECT_NE(r.output.find(text), std::string::npos)
            << what << ": missing '" << text << "' in:\n"
            << r.output;
    }
}

// A fresh folder under the test output, holding one file ("a_file"): output paths to refuse.
struct Scratch {
    std::filesystem::path dir;
    std::string file;
};

Scratch scratch(const std::string& name) {
    Scratch s{output_dir() / name, ""};
    std::filesystem::remove_all(s.dir);
    std::filesystem::create_directories(s.dir);
    s.file = (s.dir / "a_file").string();
    std::ofstream(s.file) << "x";
    return s;
}

// A command line refused (status 1) with an error holding the expected words, before the
// program opens a device: its output has none of `not_before`.
struct Refusal {
    std::string arguments;
    std::vector<std::string> expected;
};

void expect_refused(const std::string& run, const std::vector<Refusal>& cases,
                    const std::vector<std::string>& not_before) {
    for (const Refusal& c : cases) {
        const ProcessResult r = run_command(run + c.arguments);
        EXPECT_EQ(r.status, 1) << c.arguments << ":\n" << r.output;
        expect_all(r, c.expected, c.arguments);
        for (const std::string& text : not_before) {
            EXPECT_EQ(r.output.find(text), std::string::npos) << c.arguments << r.output;
        }
    }
}

TEST(App, HeadlessRunWritesImagesAndPrintsNodeTimings) {
    const auto out = output_dir() / "headless";
    std::filesystem::remove_all(out);
    const ProcessResult r =
        run_command(std::string(LPV_SCENES_EXE) +
                    " --headless --validation --scene cornell --width 160 --height 120" +
                    " --frames 2 --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    for (const char* text : {"frame 1/2:", "frame 2/2:", "direct.shadows", "direct.shade",
                             "summary over 2 frames", "validation: 0 errors"}) {
        EXPECT_NE(r.output.find(text), std::string::npos) << "missing '" << text << "' in:\n"
                                                          << r.output;
    }
    for (const char* file : {"cornell.png", "cornell.final.exr", "cornell.direct.exr",
                             "cornell.albedo.exr", "cornell.normal.exr", "cornell.direct.png"}) {
        EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
    }
    const img::Image final = img::read_exr(out / "cornell.final.exr");
    EXPECT_EQ(final.width, 160u);
    EXPECT_GT(img::mean(final).r, 0.01);
}

TEST(App, BadInputGetsAClearError) {
    const ProcessResult scene =
        run_command(std::string(LPV_SCENES_EXE) + " --headless --scene /nonexistent/scene.gltf");
    EXPECT_EQ(scene.status, 1);
    EXPECT_NE(scene.output.find("/nonexistent/scene.gltf"), std::string::npos) << scene.output;
    const ProcessResult option = run_command(std::string(LPV_SCENES_EXE) + " --width 0");
    EXPECT_EQ(option.status, 1);
    EXPECT_NE(option.output.find("--width"), std::string::npos) << option.output;
    const ProcessResult name =
        run_command(std::string(LPV_SCENES_EXE) + " --headless --scene sponza");
    EXPECT_EQ(name.status, 1);
    EXPECT_NE(name.output.find("atrium"), std::string::npos) << name.output;
    // A blackboard image that the frame does not make: the error lists those it does.
    const ProcessResult layer =
        run_command(std::string(LPV_SCENES_EXE) +
                    " --headless --scene cornell --width 32 --height 24 --frames 1 --out " +
                    (output_dir() / "no_layer").string() + " --layers lpv.nothere");
    EXPECT_EQ(layer.status, 1);
    expect_all(layer, {"layer 'lpv.nothere'", "its blackboard has:", "lpv.rsm.flux"}, "a layer");
}

TEST(App, BadOptionsAreRefusedBeforeTheFirstFrame) {
    const auto [dir, file] = scratch("bad_options");
    const std::string run = std::string(LPV_SCENES_EXE) + " --headless --scene cornell ";
    // Refused up front: nothing rendered, not even the device opened.
    expect_refused(
        run,
        {
            {"--sun -90,0", {"--sun", "below the horizon"}},
            {"--sun-dir 0,1,0", {"--sun-dir", "upwards"}},
            {"--sun-irradiance 1e7", {"--sun-irradiance", "out of range"}},
            {"--out " + file, {"--out " + file, "is a file, not a folder"}},
            {"--out /proc/lpv_out", {"--out /proc/lpv_out", "cannot create the folder"}},
            {"--graph-dot /proc/x.dot", {"--graph-dot /proc/x.dot", "cannot be written"}},
            {"--graph-dot " + dir.string() + "/missing/x.dot", {"--graph-dot", "does not exist"}},
            {"--layers final,final", {"--layers", "'final' is listed twice"}},
            {"--screenshot x.png", {"--screenshot", "needs a window"}},
            {"--propagator magic", {"propagator 'magic'", "compute-scatter-slots"}},
            // A forgotten value is not taken from the next option.
            {"--out --validation", {"option --out needs a value", "got the option '--validation'"}},
            {"--layers ''", {"option --layers needs a value", "got ''"}},
            {"--layers final,,ldr", {"--layers", "an empty item"}},
            {"--layers none,final", {"'none' cannot be listed with others"}},
            // Numbers out of range say so, whatever their size or sign.
            {"--width -1", {"--width = -1 is out of range"}},
            {"--fov 1e40", {"--fov = 1e40 is out of range"}},
            {"--grid 99999999999999999999999", {"--grid", "is out of range"}},
            {"--fov nan", {"--fov expects a finite number"}},
            {"--camera 1,2,3,4,5,6,", {"--camera expects 6 comma-separated numbers"}},
            {"--sun 91,0", {"--sun", "90 is the zenith"}},
            {"--gi off --layers indirect", {"--layers indirect", "--gi off"}},
            {"--sun 30,0 --sun-dir 0,-1,0", {"--sun and --sun-dir cannot both be given"}},
            {"--window", {"--headless and --window cannot both be given"}},
            {"--sky-radiance 1,1,1", {"--sky-radiance", "add --sky-light on"}},
            {"--cell-size 50", {"--cell-size 50", "under 2 cells", "leave the option out"}},
            {"--sky-light on --sky-radiance 1e6,0,0", {"--sky-radiance 1e6,0,0", "16-bit"}},
        },
        {"frame 1/"});
}

TEST(App, CellsTooFineForTheSceneAreWarnedOf) {
    // Four cascades of 32 cells of 0.5 mm cover 12.8 cm; the built-in Cornell box is 57 cm across.
    const ProcessResult r = run_command(std::string(LPV_SCENES_EXE) +
                                        " --headless --scene cornell --width 32 --height 24" +
                                        " --frames 1 --layers none --cell-size 0.0005");
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("warning: --cell-size 0.0005: the coarsest cascade is 0.128 m wide"),
              std::string::npos)
        << r.output;
}

TEST(App, AFrameThatOverflowsItsTargetsIsAnErrorThatSaysWhatToLower) {
    // The brightest sun allowed and ten times the indirect light: the frame's f16 layers overflow.
    const ProcessResult r = run_command(
        std::string(LPV_SCENES_EXE) +
        " --headless --width 64 --height 48 --frames 1 --layers indirect --sun-irradiance 100000"
        " --gi-intensity 10 --out " +
        (output_dir() / "overflow").string());
    EXPECT_EQ(r.status, 1) << r.output;
    expect_all(r, {"NaN, infinite or saturated pixels in indirect", "16-bit", "--gi-intensity"},
               "overflow");
}

TEST(App, AnEmissionSaturatedByTheSunIsAnErrorNotACappedImage) {
    // lavapipe's 16-bit stores clamp to 65504 where other devices give inf: both are overflow.
    const auto dir = output_dir() / "saturated";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    GltfWriter w;
    w.vec3({{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}});
    const std::filesystem::path gltf =
        w.write(dir, "glowing",
                R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"material":0}]}],)"
                R"("materials":[{"emissiveFactor":[60000,0,0],)"
                R"("pbrMetallicRoughness":{"metallicFactor":0}}],)"
                R"("nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0)");
    const std::string run = std::string(LPV_SCENES_EXE) + " --headless --scene " + gltf.string() +
                            " --width 32 --height 24 --frames 1 --layers direct --gi off --out " +
                            dir.string() + " --sun-dir 0,-0.2,-1";
    const ProcessResult lit = run_command(run + " --sun-irradiance 100000");
    EXPECT_EQ(lit.status, 1) << lit.output;
    expect_all(lit, {"saturated pixels in direct", "the scene's emission"}, "saturated");
    // The emission alone fits.
    EXPECT_EQ(run_command(run + " --sun-irradiance 1").status, 0);
}

TEST(App, EmissiveSurfacesAreListedAndTooManyForTheirPointsAreAWarning) {
    // A white floor under an emissive ceiling of 4 m x 4 m, 1 m over it.
    const auto dir = output_dir() / "emitters";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    GltfWriter w;
    w.vec3({{-2, 0, 2},
            {2, 0, 2},
            {2, 0, -2},
            {-2, 0, -2},  // the floor, facing up
            {-2, 1, -2},
            {2, 1, -2},
            {2, 1, 2},
            {-2, 1, 2}});  // the ceiling, facing down
    w.indices16({0, 1, 2, 0, 2, 3});
    w.indices16({4, 5, 6, 4, 6, 7});
    const std::filesystem::path gltf = w.write(
        dir, "ceiling",
        R"(,"meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"material":0}]},)"
        R"({"primitives":[{"attributes":{"POSITION":0},"indices":2,"material":1}]}],)"
        R"("materials":[{"pbrMetallicRoughness":{"metallicFactor":0}},)"
        R"({"emissiveFactor":[1,1,1],"pbrMetallicRoughness":{"metallicFactor":0}}],)"
        R"("nodes":[{"mesh":0},{"mesh":1}],"scenes":[{"nodes":[0,1]}],"scene":0)");
    const std::string run = std::string(LPV_SCENES_EXE) + " --headless --scene " + gltf.string() +
                            " --width 32 --height 24 --frames 1 --layers indirect --out " +
                            dir.string() + " --sun-irradiance 0";
    // The scene's 1 m height makes 1/8 m cells and the finest cascade's emitter points 1/16 m
    // apart: 2 x 91^2 for the ceiling's two triangles (their 5.66 m diagonal in 91 steps), under
    // lpv::kMaxEmitterPoints; the coarser cascades' at 1/8, 1/4 and 1/2 m, 2 x (46^2 + 23^2 +
    // 12^2). At 1/40 m cells the finest would need 2 x 453^2.
    const ProcessResult fits = run_command(run);
    EXPECT_EQ(fits.status, 0) << fits.output;
    expect_all(fits,
               {"emitters: 22140 points over 4 cascades, 16562 in the finest at 0.0625 m, "
                "lighting the scene through the GI"},
               "listed");
    EXPECT_EQ(fits.output.find("may show as spots"), std::string::npos) << fits.output;
    const ProcessResult coarse = run_command(run + " --cell-size 0.025");
    EXPECT_EQ(coarse.status, 0) << coarse.output;
    expect_all(coarse,
               {"warning: the emissive surfaces need more than 65536 points at half the cell "
                "of cascade 0 (0.0125 m)",
                "their light may show as spots"},
               "too many");
    // Their light reaches the floor: the indirect layer is not black.
    EXPECT_GT(img::mean(img::read_exr(dir / "ceiling.indirect.exr")).r, 0.0);
}

TEST(App, TheScorersBadInputIsRefusedBeforeRenderingWithWhatToDo) {
    const auto [dir, file] = scratch("score_bad");
    // Kit scenes whose descriptions have a field of the wrong type, or a region index that
    // index.exr cannot hold.
    std::filesystem::create_directories(dir / "kit" / "bad");
    std::ofstream(dir / "kit" / "bad" / "scene.json")
        << R"({"regions":{},"groups":{},"sun":{"irradiance_W_per_m2":"strong"},)"
        << R"("files":{"gltf":"bad.gltf"}})";
    std::filesystem::create_directories(dir / "kit" / "half");
    std::ofstream(dir / "kit" / "half" / "scene.json")
        << R"({"regions":{"floor":2.5},"groups":{},"sun":{"irradiance_W_per_m2":1},)"
        << R"("files":{"gltf":"half.gltf"}})";
    // A kit scene whose sun turns (make_truth.py --sun-turns) list more turns than means.
    std::filesystem::copy(std::filesystem::path(LPV_TRUTH_KIT_DIR) / "cornell",
                          dir / "kit" / "turns", std::filesystem::copy_options::recursive);
    std::ofstream(dir / "kit" / "turns" / "sun_turns.json")
        << R"({"turns_deg":[0,0.5],"indirect_mean":[0.004]})";
    // Truths in the shared layout: one with two scenes, one whose normals are of another size.
    for (const char* name : {"two", "sizes"}) {
        std::filesystem::create_directories(dir / name / "truth");
        std::ofstream(dir / name / "scene_info.json") << R"({"sun":{"strength_W_per_m2":3}})";
        std::ofstream(dir / name / "a.gltf") << "{}";
    }
    std::ofstream(dir / "two" / "b.gltf") << "{}";
    for (const char* exr : {"direct", "indirect", "albedo", "normal"}) {
        const uint32_t side = std::string(exr) == "normal" ? 4 : 8;
        img::write_exr(dir / "sizes" / "truth" / (std::string(exr) + ".exr"),
                       img::Image(side, side));
    }
    const std::string run = std::string(LPV_SCORE_EXE) + " --scenes cornell --rsm 16 --grid 16 ";
    // Before the device opens ("device: ..."), and with one program name, not two.
    expect_refused(
        run,
        {
            {"--out /proc/x", {"--out /proc/x", "cannot create the folder"}},
            {"--json " + dir.string(), {"--json", "is a folder, not a file"}},
            {"--json " + dir.string() + "/missing/x.json", {"--json", "does not exist"}},
            {"--scenes nosuch", {"--scenes nosuch: no such scene in the kit", "cornell", "town"}},
            {"--scenes " + file, {"is a file; give a kit scene's name"}},
            {"--scenes " + dir.string(), {"holds neither a kit scene"}},
            {"--scenes cornell,cornell", {"--scenes: 'cornell' is listed twice"}},
            {"--scenes ''", {"option --scenes needs a value"}},
            {"--scenes " + (dir / "two").string(), {"holds two .gltf files (", "a.gltf", "b.gltf"}},
            {"--scenes " + (dir / "sizes").string(), {"differ in size (4x4 vs 8x8)"}},
            {"--images " + (dir / "nothing").string(), {"there is no cornell.indirect.exr"}},
            {"--kit " + (dir / "kit").string() + " --scenes half",
             {"/regions/floor is 2.5, not a whole number of at least 1"}},
            {"--kit " + (dir / "kit").string() + " --scenes bad",
             {"scene.json is not a valid scene description: at /sun/irradiance_W_per_m2"}},
            {"--kit " + (dir / "kit").string() + " --scenes turns",
             {"sun_turns.json: 2 turns but 1 means"}},
        },
        {"device:", "lpv_score: lpv_score"});
    // An earlier run's JSON survives a run that fails after the output checks (no truth of
    // three bounces).
    const std::filesystem::path earlier = dir / "earlier.json";
    std::ofstream(earlier) << R"({"kept":1})";
    EXPECT_EQ(run_command(run + "--bounces 3 --json " + earlier.string()).status, 1);
    std::ifstream kept(earlier);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(kept), {}), R"({"kept":1})");
    // A frame that overflows is an error, not NaN scores and success.
    const ProcessResult nan =
        run_command(run + "--gi-intensity 1000000 --out " + (dir / "images").string());
    EXPECT_EQ(nan.status, 1) << nan.output;
    EXPECT_NE(nan.output.find("NaN, infinite or saturated pixels"), std::string::npos)
        << nan.output;
}

TEST(App, TheLoadersWarningsArePrinted) {
    // A point light and a missing texture image are skipped, and the user is told.
    const auto dir = output_dir() / "warnings";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    GltfWriter w;
    w.vec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    const std::string rest =
        R"(,"extensionsUsed":["KHR_lights_punctual"],"extensions":{"KHR_lights_punctual":)"
        R"({"lights":[{"type":"point","name":"bulb","intensity":10}]}},)"
        R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"material":0}]}],)"
        R"("materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],)"
        R"("textures":[{"source":0}],"images":[{"uri":"missing.png"}],)"
        R"("nodes":[{"mesh":0},{"extensions":{"KHR_lights_punctual":{"light":0}}}],)"
        R"("scenes":[{"nodes":[0,1]}],"scene":0)";
    const std::filesystem::path gltf = w.write(dir, "warned", rest);
    const ProcessResult r =
        run_command(std::string(LPV_SCENES_EXE) + " --headless --scene " + gltf.string() +
                    " --width 32 --height 24 --frames 1 --layers none");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const std::string& text :
         {"warning: " + gltf.string() + ": light 0 ('bulb'): point lights are not supported",
          std::string("image 0 ('missing.png') could not be read")}) {
        EXPECT_NE(r.output.find(text), std::string::npos) << "missing '" << text << "' in:\n"
                                                          << r.output;
    }
}

TEST(App, AFaultDuringAFrameEndsTheRunWithAClearErrorAndNoHang) {
    // ENGINE_INJECT_FAULT (engine/include/engine/vk/faults.hpp) fails the second frame's
    // submission as a lost device would, or the first block allocation as exhausted memory.
    const std::string run = std::string(LPV_SCENES_EXE) +
                            " --headless --scene cornell --width 64 --height 48 --frames 3" +
                            " --layers none --validation";
    const ProcessResult lost = run_command("ENGINE_INJECT_FAULT=device-lost:1 " + run);
    EXPECT_EQ(lost.status, 1) << lost.output;
    EXPECT_NE(lost.output.find("frame 1/3"), std::string::npos) << lost.output;
    EXPECT_EQ(lost.output.find("frame 2/3"), std::string::npos) << lost.output;
    EXPECT_NE(lost.output.find("lpv_scenes: error: the GPU device was lost"), std::string::npos)
        << lost.output;
    const ProcessResult memory = run_command("ENGINE_INJECT_FAULT=out-of-memory " + run);
    EXPECT_EQ(memory.status, 1) << memory.output;
    EXPECT_NE(memory.output.find("lpv_scenes: error: out of device memory"), std::string::npos)
        << memory.output;
    for (const ProcessResult* r : {&lost, &memory}) {
        EXPECT_EQ(r->output.find("[vulkan error]"), std::string::npos) << r->output;
    }
}

TEST(App, HelpDocumentsEveryOption) {
    const ProcessResult r = run_command(std::string(LPV_SCENES_EXE) + " --help");
    ASSERT_EQ(r.status, 0);
    for (const char* option :
         {"--scene", "--width", "--height", "--frames", "--camera", "--sun", "--out", "--device",
          "--headless", "--window", "--layers", "--list-devices"}) {
        EXPECT_NE(r.output.find(option), std::string::npos) << option;
    }
}

TEST(App, WindowedModePresentsANonBlackImageUnderXvfb) {
    if (std::system("command -v xvfb-run > /dev/null") != 0)
        GTEST_SKIP() << "xvfb-run is not installed";
    const auto shot = output_dir() / "window.png";
    std::filesystem::remove(shot);
    const ProcessResult r = run_command(
        "xvfb-run -a -s '-screen 0 1024x768x24' " + std::string(LPV_SCENES_EXE) +
        " --window --validation --scene cornell --width 320 --height 240 --frames 4 --screenshot " +
        shot.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("4 frames presented"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("validation: 0 errors"), std::string::npos) << r.output;
    ASSERT_TRUE(std::filesystem::exists(shot));
    const img::Image image = img::read_png(shot);
    EXPECT_EQ(image.width, 320u);
    const img::Mean m = img::mean(image);
    EXPECT_GT(m.r + m.g + m.b, 0.03) << "the presented frame is black";
}

}  // namespace
}  // namespace eng::test
