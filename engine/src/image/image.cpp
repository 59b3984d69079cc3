#include "engine/image/image.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "engine/util/error.hpp"

namespace eng::img {

// IEEE 754 binary16, by hand so that the core needs no half-float library; rounding is to
// nearest, ties to even, as the GPU's conversions (tests/image checks every half and a sweep of
// floats against Imath).
float half_to_float(uint16_t bits) {
    const uint32_t sign = uint32_t(bits & 0x8000u) << 16;
    const uint32_t exponent = (bits >> 10) & 0x1fu;
    const uint32_t mantissa = bits & 0x3ffu;
    if (exponent == 0) {  // zero and subnormals: mantissa * 2^-24
        const float magnitude = float(mantissa) * 0x1p-24f;
        return sign ? -magnitude : magnitude;
    }
    if (exponent == 31) return std::bit_cast<float>(sign | 0x7f800000u | (mantissa << 13));
    return std::bit_cast<float>(sign | ((exponent + 112u) << 23) | (mantissa << 13));
}

uint16_t float_to_half(float value) {
    const uint32_t f = std::bit_cast<uint32_t>(value);
    const auto sign = uint16_t((f >> 16) & 0x8000u);
    const uint32_t magnitude = f & 0x7fffffffu;
    if (magnitude > 0x7f800000u) {  // NaN: stays a (quiet) NaN
        return uint16_t(sign | 0x7e00u | ((magnitude >> 13) & 0x3ffu));
    }
    if (magnitude >= 0x477ff000u) return uint16_t(sign | 0x7c00u);  // >= 65520: infinity
    if (magnitude < 0x38800000u) {
        // Below 2^-14: a subnormal half, mantissa = value * 2^24 rounded (exact scaling).
        const float scaled = std::bit_cast<float>(magnitude) * 0x1p24f;
        return uint16_t(sign | uint32_t(std::nearbyint(scaled)));
    }
    uint32_t h = (magnitude - 0x38000000u) >> 13;  // exponent rebiased from 127 to 15
    const uint32_t rest = magnitude & 0x1fffu;
    if (rest > 0x1000u || (rest == 0x1000u && (h & 1u))) ++h;  // a carry bumps the exponent
    return uint16_t(sign | h);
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
