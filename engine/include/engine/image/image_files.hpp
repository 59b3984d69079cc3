#pragma once
// Image files, in lpv::assets (OpenEXR and stb): linear HDR OpenEXR (32-bit float RGBA) and
// tone-mapped sRGB PNG.
#include <filesystem>

#include "engine/image/image.hpp"

namespace eng::img {

void write_exr(const std::filesystem::path& path, const Image& image);
Image read_exr(const std::filesystem::path& path);
void write_png(const std::filesystem::path& path, const Image& image,
               const PngOptions& options = {});
// 8-bit PNG, sRGB-decoded to linear unless `srgb` is false.
Image read_png(const std::filesystem::path& path, bool srgb = true);

}  // namespace eng::img
