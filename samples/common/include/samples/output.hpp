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

// Output paths are checked before the first frame, so a bad one does not cost a whole run.
// `folder` (the value of `option`, e.g. "--out") is created if needed and must take a file;
// `file` (e.g. --graph-dot) is created empty in an existing folder. Both throw eng::Error
// naming the option, the path and the problem.
void prepare_folder(const std::filesystem::path& folder, const std::string& option);
void prepare_file(const std::filesystem::path& file, const std::string& option);

// Throws eng::Error naming the layers in `layers` that hold NaN, infinite or saturated (the
// largest half float) pixels ("layer (N pixels)") and what overflows them: a frame that
// overflowed must not pass as an image.
void check_finite_layers(const Renderer& renderer, const std::vector<std::string>& layers);

// PNG encoding of a layer given the frame's tone mapping.
eng::img::PngOptions png_options(const std::string& layer, const direct::ToneMapSettings& tonemap);

}  // namespace samples
