// libFuzzer target on the glTF loader: every input is a .gltf or .glb file's bytes (the loader
// tells them apart by the GLB magic). Its URIs resolve in the folder named by GLTF_FUZZ_ASSETS
// (the seed corpus, so that the seeds' .bin and .png files are found), or in an empty folder.
//
// The contract under test: a file either loads or throws eng::Error. Anything else (a crash, a
// sanitizer report, another exception, a hang past -timeout) is a bug; libFuzzer saves the
// input, which then goes into tests/fuzz/regressions/ (replayed by scene_tests).
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <span>

#include "engine/scene/gltf.hpp"
#include "engine/util/error.hpp"

namespace {

std::filesystem::path asset_path() {
    static const std::filesystem::path path = [] {
        if (const char* dir = std::getenv("GLTF_FUZZ_ASSETS")) {
            return std::filesystem::path(dir) / "input.gltf";
        }
        const auto dir = std::filesystem::temp_directory_path() / "gltf_fuzz_assets";
        std::filesystem::create_directories(dir);
        return dir / "input.gltf";
    }();
    return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // Small limits keep each input cheap: the limits' checks are what is exercised, not the
    // decoding of large images.
    eng::scene::LoadOptions options;
    options.max_bytes = 16u << 20;
    options.max_image_pixels = 1u << 20;
    try {
        const eng::scene::Scene scene =
            eng::scene::load_gltf(std::span<const uint8_t>(data, size), asset_path(), options);
        (void)scene;
    } catch (const eng::Error&) {
        // A rejected file: what the loader promises for bad input.
    }
    return 0;
}
