#pragma once
// Writes captured layers: linear HDR OpenEXR (radiance in W/(m^2 sr), normals as-is) and a PNG
// beside each (tone-mapped like the frame for radiance layers, n * 0.5 + 0.5 for normals).
#include <filesystem>
#include <string>
#include <vector>

#include "samples/renderer.hpp"

namespace samples {

struct WrittenFile {
    std::string layer;
    std::filesystem::path path;
};

std::vector<WrittenFile> write_layers(const Renderer& renderer,
                                      const std::vector<std::string>& layers,
                                      const std::filesystem::path& folder,
                                      const std::string& prefix);

// PNG encoding of a layer given the frame's tone mapping.
eng::img::PngOptions png_options(const std::string& layer, const direct::ToneMapSettings& tonemap);

}  // namespace samples
