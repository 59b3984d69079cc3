#include "engine/image/image_files.hpp"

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

}  // namespace eng::img
