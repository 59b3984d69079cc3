#include "truth/score.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/image/image_files.hpp"
#include "engine/util/error.hpp"

namespace truth {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

int region_of(const TruthScene& t, size_t pixel) {
    return int(std::lround(t.index.pixels[pixel * 4]));
}

// The 99th percentile of the truth's direct luminance over surface pixels.
double direct_scale(const TruthScene& t) {
    std::vector<float> lum;
    for (size_t i = 0; i < size_t(t.width()) * t.height(); ++i) {
        if (region_of(t, i) > 0) lum.push_back(luminance(&t.direct.pixels[i * 4]));
    }
    if (lum.empty()) return 0.0;
    const size_t k = std::min(lum.size() - 1, size_t(0.99 * double(lum.size())));
    std::nth_element(lum.begin(), lum.begin() + std::ptrdiff_t(k), lum.end());
    return lum[k];
}

struct Sums {
    double ours = 0, truth = 0, oo = 0, tt = 0, ot = 0;
    size_t n = 0;
    void add(double a, double b) {
        ours += a;
        truth += b;
        oo += a * a;
        tt += b * b;
        ot += a * b;
        ++n;
    }
    void add(const Sums& o) {
        ours += o.ours;
        truth += o.truth;
        oo += o.oo;
        tt += o.tt;
        ot += o.ot;
        n += o.n;
    }
    double correlation() const {
        const double m = double(n), a = ours / m, t = truth / m;
        return (ot / m - a * t) / std::sqrt((oo / m - a * a) * (tt / m - t * t));
    }
    RegionScore mean() const {
        if (n == 0) return {kNan, kNan, 0, kNan};
        return {ours / double(n), truth / double(n), n, correlation()};
    }
};

}  // namespace

float luminance(const float* rgb) {
    return 0.2126f * rgb[0] + 0.7152f * rgb[1] + 0.0722f * rgb[2];
}

Score score(const eng::img::Image& ours, const TruthScene& t) {
    if (ours.width != t.width() || ours.height != t.height()) {
        eng::fail(
            "truth score: our image is {}x{}, the truth of '{}' is {}x{}; render at the "
            "truth's size",
            ours.width, ours.height, t.name, t.width(), t.height());
    }
    const double scale = direct_scale(t);
    Score s;
    Sums all, sunlit, shadowed;
    std::map<int, Sums> per_region;
    for (size_t i = 0; i < size_t(t.width()) * t.height(); ++i) {
        const int region = region_of(t, i);
        if (region <= 0) continue;
        const double a = luminance(&ours.pixels[i * 4]);
        const double b = luminance(&t.indirect.pixels[i * 4]);
        if (!std::isfinite(a)) {
            ++s.nonfinite;
            continue;
        }
        all.add(a, b);
        const double d = luminance(&t.direct.pixels[i * 4]);
        if (d > 0.0 && d >= 0.05 * scale) sunlit.add(a, b);
        if (d <= 1e-3 * scale) shadowed.add(a, b);
        per_region[region].add(a, b);
    }
    s.surface_pixels = all.n + s.nonfinite;
    s.all = all.mean();
    s.sunlit = sunlit.mean();
    s.shadowed = shadowed.mean();
    s.energy = all.ours / all.truth;
    s.correlation = all.correlation();
    auto region_score = [&](const std::vector<int>& ids) {
        Sums sum;
        for (int id : ids) {
            if (auto it = per_region.find(id); it != per_region.end()) sum.add(it->second);
        }
        return sum.mean();
    };
    for (const auto& [name, id] : t.regions) s.regions[name] = region_score({id});
    for (const auto& [name, list] : t.groups) s.regions[name] = region_score(t.region_ids(name));
    if (s.nonfinite > 0 || all.n == 0) {
        s.energy = s.correlation = kNan;
        s.all = s.sunlit = s.shadowed = {kNan, kNan, 0, kNan};
        for (auto& [name, r] : s.regions) r = {kNan, kNan, r.pixels, kNan};
    }
    return s;
}

eng::img::Image side_by_side(const eng::img::Image& ours, const TruthScene& t) {
    const uint32_t w = t.width(), h = t.height();
    std::vector<float> lum;
    for (size_t i = 0; i < size_t(w) * h; ++i) {
        if (region_of(t, i) > 0) lum.push_back(luminance(&t.indirect.pixels[i * 4]));
    }
    double exposure = 1.0;
    if (!lum.empty()) {
        const size_t k = std::min(lum.size() - 1, size_t(0.98 * double(lum.size())));
        std::nth_element(lum.begin(), lum.begin() + std::ptrdiff_t(k), lum.end());
        if (lum[k] > 0.0f) exposure = 0.8 / lum[k];
    }
    eng::img::Image out(3 * w, h);
    for (uint32_t y = 0; y < h; ++y) {
        for (uint32_t x = 0; x < w; ++x) {
            const float* tr = t.indirect.at(x, y);
            const float* us = ours.at(x, y);
            for (int c = 0; c < 3; ++c) {
                out.at(x, y)[c] = float(exposure) * tr[c];
                out.at(w + x, y)[c] = float(exposure) * us[c];
            }
            const float d = float(exposure) * (luminance(us) - luminance(tr));
            float* px = out.at(2 * w + x, y);
            if (!std::isfinite(d)) {
                px[0] = 1.0f, px[1] = 0.0f, px[2] = 1.0f;  // magenta: NaN or inf
            } else {
                px[0] = std::max(d, 0.0f);
                px[1] = 0.0f;
                px[2] = std::max(-d, 0.0f);
            }
            for (uint32_t col = 0; col < 3; ++col) out.at(col * w + x, y)[3] = 1.0f;
        }
    }
    return out;
}

void write_side_by_side(const std::filesystem::path& png, const eng::img::Image& ours,
                        const TruthScene& t) {
    eng::img::write_png(png, side_by_side(ours, t), {1.0f, eng::img::ToneMap::Clamp});
}

}  // namespace truth
