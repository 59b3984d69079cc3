#include "samples/output.hpp"

#include <cmath>
#include <fstream>
#include <system_error>

#include "engine/image/image_files.hpp"
#include "engine/util/error.hpp"

namespace samples {

namespace fs = std::filesystem;

void prepare_folder(const fs::path& folder, const std::string& option) {
    std::error_code ec;
    if (fs::exists(folder, ec) && !fs::is_directory(folder, ec)) {
        eng::fail("{} {}: is a file, not a folder; name a folder for the output", option,
                  folder.string());
    }
    fs::create_directories(folder, ec);
    if (ec)
        eng::fail("{} {}: cannot create the folder ({})", option, folder.string(), ec.message());
    // Permissions alone do not say (root, read-only mounts, /proc): try a file.
    const fs::path probe = folder / ".write-test";
    {
        std::ofstream out(probe);
        if (!out) eng::fail("{} {}: the folder is not writable", option, folder.string());
    }
    fs::remove(probe, ec);
}

void prepare_file(const fs::path& file, const std::string& option) {
    std::error_code ec;
    if (fs::is_directory(file, ec)) {
        eng::fail("{} {}: is a folder, not a file", option, file.string());
    }
    const fs::path parent = file.parent_path().empty() ? fs::path(".") : file.parent_path();
    if (!fs::is_directory(parent, ec)) {
        eng::fail("{} {}: the folder {} does not exist", option, file.string(), parent.string());
    }
    // Checked without truncating: a run that fails later must not have emptied an earlier
    // run's file; a file created only for the check goes again.
    const bool existed = fs::exists(file, ec);
    {
        std::ofstream out(file, std::ios::app);
        if (!out) eng::fail("{} {}: cannot be written", option, file.string());
    }
    if (!existed) fs::remove(file, ec);
}

void check_finite_layers(const Renderer& renderer, const std::vector<std::string>& layers) {
    std::string bad;
    for (const std::string& layer : layers) {
        const eng::img::Image image = renderer.layer(layer);
        // A 16-bit store of too much light gives inf, or (lavapipe) the largest half, 65504.
        const auto overflowed = [](float v) { return !(std::abs(v) < 65504.0f); };
        size_t count = 0;
        for (size_t i = 0; i < image.pixels.size(); i += 4) {
            if (overflowed(image.pixels[i]) || overflowed(image.pixels[i + 1]) ||
                overflowed(image.pixels[i + 2])) {
                ++count;
            }
        }
        if (count > 0)
            bad += fmt::format("{}{} ({} pixels)", bad.empty() ? "" : ", ", layer, count);
    }
    if (bad.empty()) return;
    eng::fail(
        "the frame has NaN, infinite or saturated pixels in {}: its light overflowed the 16-bit "
        "float targets (largest 65504); lower --sun-irradiance, --gi-intensity or --sky-radiance "
        "(or the scene's emission)",
        bad);
}

eng::img::PngOptions png_options(const std::string& layer, const direct::ToneMapSettings& t) {
    if (layer == "albedo" || layer == "normal" || layer == "ldr")
        return {1.0f, eng::img::ToneMap::Clamp};
    if (layer == "depth") return {1.0f, eng::img::ToneMap::Clamp};
    return {t.exposure, t.op};
}

std::vector<WrittenFile> write_layers(const Renderer& renderer,
                                      const std::vector<std::string>& layers,
                                      const std::filesystem::path& folder,
                                      const std::string& prefix) {
    std::filesystem::create_directories(folder);
    std::vector<WrittenFile> written;
    for (const std::string& layer : layers) {
        eng::img::Image image = renderer.layer(layer);
        const std::string stem = prefix + "." + layer;
        if (layer == "ldr") {
            const auto png = folder / (prefix + ".png");
            eng::img::write_png(png, image);
            written.push_back({layer, png});
            continue;
        }
        const auto exr = folder / (stem + ".exr");
        eng::img::write_exr(exr, image);
        written.push_back({layer, exr});
        eng::img::Image shown = image;
        if (layer == "normal") {
            for (size_t i = 0; i < shown.pixels.size(); ++i) {
                if (i % 4 != 3) shown.pixels[i] = shown.pixels[i] * 0.5f + 0.5f;
            }
        }
        const auto png = folder / (stem + ".png");
        eng::img::write_png(png, shown, png_options(layer, renderer.settings.tonemap));
        written.push_back({layer, png});
    }
    return written;
}

}  // namespace samples
