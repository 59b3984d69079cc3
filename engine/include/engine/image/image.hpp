#pragma once
// CPU images: linear float RGBA, row 0 at the top. Decoded from the texel formats the renderer
// reads back; compared with tolerances for the image tests. Image files (OpenEXR, PNG):
// engine/image/image_files.hpp, in lpv::assets.
#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace eng::img {

struct Image {
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<float> pixels;  // 4 floats per pixel, row-major

    Image() = default;
    Image(uint32_t w, uint32_t h) : width(w), height(h), pixels(size_t(w) * h * 4, 0.0f) {}
    float* at(uint32_t x, uint32_t y) { return &pixels[(size_t(y) * width + x) * 4]; }
    const float* at(uint32_t x, uint32_t y) const { return &pixels[(size_t(y) * width + x) * 4]; }
    bool empty() const { return pixels.empty(); }
};

// Texels read back from an image of `format` (tightly packed) as linear float RGBA. sRGB formats
// are decoded; single-channel formats fill red (green, blue 0, alpha 1).
Image decode(std::span<const std::byte> texels, VkFormat format, uint32_t width, uint32_t height);

enum class ToneMap { Clamp, Reinhard, Aces };

struct PngOptions {
    float exposure = 1.0f;  // multiplies linear values before tone mapping
    ToneMap tone_map = ToneMap::Clamp;
};

// The tone-mapping curves, shared with the GPU tone-map pass's CPU reference.
float tone_map(float linear, ToneMap op);
float linear_to_srgb(float linear);
float srgb_to_linear(float encoded);
float half_to_float(uint16_t bits);
uint16_t float_to_half(float value);

struct Difference {
    double max_abs = 0;   // largest per-channel difference (RGB)
    double mean_abs = 0;  // mean over pixels of the RGB mean difference
    double rmse = 0;
    size_t pixels_over = 0;  // pixels whose max RGB difference exceeds the tolerance (or is NaN)
    size_t nonfinite = 0;    // pixels with a NaN or infinite difference (max_abs is then inf)
    double fraction_over = 0;
    Image diff;  // |a - b| per channel, alpha 1
};

// Throws eng::Error if the sizes differ.
Difference compare(const Image& actual, const Image& expected, float tolerance);

// Mean of each RGB channel over the image (or the pixels where `mask` has alpha > 0.5).
struct Mean {
    double r = 0, g = 0, b = 0;
};
Mean mean(const Image& image);

}  // namespace eng::img
