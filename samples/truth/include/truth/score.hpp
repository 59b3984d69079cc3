#pragma once
// Scores an image of indirect light against a truth scene, on luminance over the pixels that
// show a surface in the truth:
//  - energy: sum of ours / sum of the truth;
//  - correlation: Pearson's, per pixel;
//  - sunlit and shadowed: the same energy ratio over the pixels that the truth's direct light
//    shows lit (at least 5 % of its 99th percentile) and in shadow (at most 0.1 % of it);
//  - regions: the mean of ours and of the truth over each region and group of the scene.
// Every number is NaN when our image has a non-finite pixel on a surface (nonfinite counts
// them), so that no comparison with a range can pass on a broken image.
#include <array>
#include <filesystem>
#include <map>
#include <string>

#include "engine/image/image.hpp"
#include "truth/kit.hpp"

namespace truth {

struct RegionScore {
    double ours = 0.0;   // mean luminance
    double truth = 0.0;  // mean luminance
    size_t pixels = 0;
    double correlation = 0.0;  // Pearson's, per pixel, over the region
    double ratio() const { return ours / truth; }
};

struct Score {
    size_t surface_pixels = 0;
    size_t nonfinite = 0;
    double energy = 0.0;
    double correlation = 0.0;
    RegionScore all, sunlit, shadowed;
    std::map<std::string, RegionScore> regions;  // every region and group
};

float luminance(const float* rgb);

// The finest cells at which a scene is scored again to see how much of a score is where its
// walls happen to fall on the grid: these multiples of its own (lpv_score --cell-sweep, and the
// tests that must hold at every one).
inline constexpr std::array<float, 10> kCellSweep = {0.8f,  0.85f, 0.9f,  0.95f, 1.0f,
                                                     1.05f, 1.1f,  1.15f, 1.2f,  1.25f};

// Throws eng::Error if the image's size differs from the truth's.
Score score(const eng::img::Image& ours, const TruthScene& truth);

// truth | ours | difference, the first two at one exposure (the truth's 98th percentile of
// luminance at 0.8), the difference of luminance red where ours is brighter and blue where it
// is darker, at the same scale.
eng::img::Image side_by_side(const eng::img::Image& ours, const TruthScene& truth);
void write_side_by_side(const std::filesystem::path& png, const eng::img::Image& ours,
                        const TruthScene& truth);

}  // namespace truth
