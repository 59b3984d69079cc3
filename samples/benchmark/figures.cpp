#include "figures.hpp"

#include <stb_easy_font.h>

#include <algorithm>

namespace bench {
namespace {

constexpr uint32_t kCaption = 22;  // pixels of caption strip above each panel

// Fills the quads stb_easy_font makes for `text` (scaled 2x) into the image, white.
void draw_text(eng::img::Image& out, uint32_t x0, uint32_t y0, const std::string& text) {
    struct Vertex {
        float x, y, z;
        unsigned char c[4];
    };
    std::vector<Vertex> quads(4 * 1000);
    std::string copy = text;
    const int n = stb_easy_font_print(0, 0, copy.data(), nullptr, quads.data(),
                                      int(quads.size() * sizeof(Vertex)));
    for (int q = 0; q < n; ++q) {
        const Vertex* v = &quads[size_t(q) * 4];
        const int xa = int(x0 + v[0].x * 2), xb = int(x0 + v[2].x * 2);
        const int ya = int(y0 + v[0].y * 2), yb = int(y0 + v[2].y * 2);
        for (int y = std::max(ya, 0); y < std::min(yb, int(out.height)); ++y) {
            for (int x = std::max(xa, 0); x < std::min(xb, int(out.width)); ++x) {
                float* p = out.at(uint32_t(x), uint32_t(y));
                p[0] = p[1] = p[2] = 1.0f;
            }
        }
    }
}

}  // namespace

eng::img::Image montage(const std::vector<Panel>& panels, int columns) {
    if (panels.empty()) return {};
    const uint32_t w = panels[0].image.width, h = panels[0].image.height;
    const int rows = (int(panels.size()) + columns - 1) / columns;
    eng::img::Image out(w * uint32_t(columns), (h + kCaption) * uint32_t(rows));
    for (size_t i = 0; i < out.pixels.size(); i += 4) out.pixels[i + 3] = 1.0f;
    for (size_t i = 0; i < panels.size(); ++i) {
        const uint32_t ox = uint32_t(i % size_t(columns)) * w,
                       oy = uint32_t(i / size_t(columns)) * (h + kCaption);
        draw_text(out, ox + 6, oy + 4, panels[i].caption);
        const auto& img = panels[i].image;
        for (uint32_t y = 0; y < std::min(h, img.height); ++y) {
            for (uint32_t x = 0; x < std::min(w, img.width); ++x) {
                const float* s = img.at(x, y);
                float* d = out.at(ox + x, oy + kCaption + y);
                std::copy(s, s + 4, d);
            }
        }
    }
    return out;
}

}  // namespace bench
