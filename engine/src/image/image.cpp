#include "engine/image/image.hpp"

#include <Imath/half.h>
#include <ImfArray.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "engine/util/error.hpp"

namespace eng::img {

float half_to_float(uint16_t bits) {
    return static_cast<float>(Imath::half(Imath::half::FromBits, bits));
}

uint16_t float_to_half(float value) {
    return Imath::half(value).bits();
}

float linear_to_srgb(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float tone_map(float x, ToneMap op) {
    x = std::max(x, 0.0f);
    switch (op) {
        case ToneMap::Clamp:
            return std::min(x, 1.0f);
        case ToneMap::Reinhard:
            return x / (1.0f + x);
        case ToneMap::Aces: {
            // Narkowicz's fit of the ACES filmic curve.
            const float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
            return std::clamp((x * (a * x + b)) / (x * (c * x + d) + e), 0.0f, 1.0f);
        }
    }
    return x;
}

Image decode(std::span<const std::byte> texels, VkFormat format, uint32_t width, uint32_t height) {
    Image out(width, height);
    const size_t n = size_t(width) * height;
    auto need = [&](size_t bytes_per_texel) {
        if (texels.size() < n * bytes_per_texel) {
            fail("decode: {} bytes for {}x{} texels of {} bytes", texels.size(), width, height,
                 bytes_per_texel);
        }
    };
    const auto* bytes = reinterpret_cast<const uint8_t*>(texels.data());
    switch (format) {
        case VK_FORMAT_R8G8B8A8_UNORM:
        case VK_FORMAT_R8G8B8A8_SRGB:
        case VK_FORMAT_B8G8R8A8_UNORM:
        case VK_FORMAT_B8G8R8A8_SRGB: {
            need(4);
            const bool srgb =
                format == VK_FORMAT_R8G8B8A8_SRGB || format == VK_FORMAT_B8G8R8A8_SRGB;
            const bool bgr =
                format == VK_FORMAT_B8G8R8A8_UNORM || format == VK_FORMAT_B8G8R8A8_SRGB;
            for (size_t i = 0; i < n; ++i) {
                for (int c = 0; c < 4; ++c) {
                    const int src = (bgr && c < 3) ? 2 - c : c;
                    float v = bytes[i * 4 + src] / 255.0f;
                    if (srgb && c < 3) v = srgb_to_linear(v);
                    out.pixels[i * 4 + c] = v;
                }
            }
            break;
        }
        case VK_FORMAT_R16G16B16A16_SFLOAT: {
            need(8);
            for (size_t i = 0; i < n * 4; ++i) {
                uint16_t bits;
                std::memcpy(&bits, bytes + i * 2, 2);
                out.pixels[i] = half_to_float(bits);
            }
            break;
        }
        case VK_FORMAT_R32G32B32A32_SFLOAT:
            need(16);
            std::memcpy(out.pixels.data(), bytes, n * 16);
            break;
        case VK_FORMAT_R32_SFLOAT:
        case VK_FORMAT_D32_SFLOAT: {
            need(4);
            for (size_t i = 0; i < n; ++i) {
                float v;
                std::memcpy(&v, bytes + i * 4, 4);
                out.pixels[i * 4 + 0] = v;
                out.pixels[i * 4 + 3] = 1.0f;
            }
            break;
        }
        default:
            fail("decode: texel format {} is not supported", static_cast<int>(format));
    }
    return out;
}

void write_exr(const std::filesystem::path& path, const Image& image) {
    if (image.empty()) fail("write_exr {}: the image is empty", path.string());
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    try {
        Imf::Header header(static_cast<int>(image.width), static_cast<int>(image.height));
        const char* names[4] = {"R", "G", "B", "A"};
        for (const char* c : names) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
        Imf::OutputFile file(path.c_str(), header);
        Imf::FrameBuffer fb;
        const size_t xs = sizeof(float) * 4, ys = xs * image.width;
        for (int c = 0; c < 4; ++c) {
            fb.insert(
                names[c],
                Imf::Slice(Imf::FLOAT,
                           reinterpret_cast<char*>(const_cast<float*>(image.pixels.data()) + c), xs,
                           ys));
        }
        file.setFrameBuffer(fb);
        file.writePixels(static_cast<int>(image.height));
    } catch (const std::exception& e) {
        fail("cannot write {}: {}", path.string(), e.what());
    }
}

Image read_exr(const std::filesystem::path& path) {
    if (!std::filesystem::exists(path)) fail("EXR file {} does not exist", path.string());
    try {
        Imf::RgbaInputFile file(path.c_str());
        const Imath::Box2i dw = file.dataWindow();
        const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
        Imf::Array2D<Imf::Rgba> px(h, w);
        file.setFrameBuffer(&px[0][0] - dw.min.x - dw.min.y * w, 1, static_cast<size_t>(w));
        file.readPixels(dw.min.y, dw.max.y);
        Image out(static_cast<uint32_t>(w), static_cast<uint32_t>(h));
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                float* p = out.at(static_cast<uint32_t>(x), static_cast<uint32_t>(y));
                p[0] = px[y][x].r;
                p[1] = px[y][x].g;
                p[2] = px[y][x].b;
                p[3] = px[y][x].a;
            }
        }
        return out;
    } catch (const std::exception& e) {
        fail("cannot read EXR {}: {}", path.string(), e.what());
    }
}

void write_png(const std::filesystem::path& path, const Image& image, const PngOptions& options) {
    if (image.empty()) fail("write_png {}: the image is empty", path.string());
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    std::vector<uint8_t> rgba(size_t(image.width) * image.height * 4);
    for (size_t i = 0; i < rgba.size(); ++i) {
        const float v = image.pixels[i];
        const bool alpha = i % 4 == 3;
        const float mapped = alpha
                                 ? std::clamp(v, 0.0f, 1.0f)
                                 : linear_to_srgb(tone_map(v * options.exposure, options.tone_map));
        rgba[i] = static_cast<uint8_t>(std::lround(mapped * 255.0f));
    }
    if (!stbi_write_png(path.c_str(), static_cast<int>(image.width), static_cast<int>(image.height),
                        4, rgba.data(), static_cast<int>(image.width * 4))) {
        fail("cannot write PNG {}", path.string());
    }
}

Image read_png(const std::filesystem::path& path, bool srgb) {
    int w = 0, h = 0, n = 0;
    stbi_uc* data = stbi_load(path.c_str(), &w, &h, &n, 4);
    if (!data) fail("cannot read PNG {}: {}", path.string(), stbi_failure_reason());
    Image out(static_cast<uint32_t>(w), static_cast<uint32_t>(h));
    for (size_t i = 0; i < out.pixels.size(); ++i) {
        const float v = data[i] / 255.0f;
        out.pixels[i] = (srgb && i % 4 != 3) ? srgb_to_linear(v) : v;
    }
    stbi_image_free(data);
    return out;
}

Difference compare(const Image& actual, const Image& expected, float tolerance) {
    if (actual.width != expected.width || actual.height != expected.height) {
        fail("image comparison: actual is {}x{}, expected {}x{}", actual.width, actual.height,
             expected.width, expected.height);
    }
    Difference d;
    d.diff = Image(actual.width, actual.height);
    const size_t n = size_t(actual.width) * actual.height;
    double sum = 0, sum_sq = 0;
    for (size_t i = 0; i < n; ++i) {
        double pixel_max = 0, pixel_sum = 0;
        bool finite = true;
        for (int c = 0; c < 3; ++c) {
            const double e =
                std::abs(double(actual.pixels[i * 4 + c]) - expected.pixels[i * 4 + c]);
            finite = finite && std::isfinite(e);
            d.diff.pixels[i * 4 + c] = static_cast<float>(e);
            pixel_max = std::max(pixel_max, e);
            pixel_sum += e;
            sum_sq += e * e;
        }
        d.diff.pixels[i * 4 + 3] = 1.0f;
        // A NaN or an infinity is a difference beyond any tolerance (std::max would drop a NaN).
        if (!finite) {
            ++d.nonfinite;
            pixel_max = std::numeric_limits<double>::infinity();
        }
        d.max_abs = std::max(d.max_abs, pixel_max);
        sum += pixel_sum / 3.0;
        if (!(pixel_max <= tolerance)) ++d.pixels_over;
    }
    d.mean_abs = sum / double(n);
    d.rmse = std::sqrt(sum_sq / double(n * 3));
    d.fraction_over = double(d.pixels_over) / double(n);
    return d;
}

Mean mean(const Image& image) {
    Mean m;
    const size_t n = size_t(image.width) * image.height;
    for (size_t i = 0; i < n; ++i) {
        m.r += image.pixels[i * 4 + 0];
        m.g += image.pixels[i * 4 + 1];
        m.b += image.pixels[i * 4 + 2];
    }
    if (n) {
        m.r /= double(n);
        m.g /= double(n);
        m.b /= double(n);
    }
    return m;
}

}  // namespace eng::img
