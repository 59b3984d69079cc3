#include "samples/output.hpp"

namespace samples {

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
