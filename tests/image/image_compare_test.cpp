// The comparisons that image and truth tests rely on must fail on a broken image: a NaN or an
// infinity is never a small difference.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/image/image.hpp"
#include "image_compare.hpp"
#include "truth/kit.hpp"
#include "truth/score.hpp"

namespace {

using eng::img::Image;

Image flat(uint32_t w, uint32_t h, float v) {
    Image im(w, h);
    for (size_t i = 0; i < im.pixels.size(); ++i) im.pixels[i] = (i % 4 == 3) ? 1.0f : v;
    return im;
}

TEST(ImageCompare, ANanOrInfinityIsADifferenceBeyondAnyTolerance) {
    const Image expected = flat(4, 3, 0.5f);
    for (float bad :
         {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
        Image actual = expected;
        actual.at(2, 1)[1] = bad;
        const eng::img::Difference d = eng::img::compare(actual, expected, 1e30f);
        EXPECT_EQ(d.nonfinite, 1u);
        EXPECT_EQ(d.pixels_over, 1u);
        EXPECT_TRUE(std::isinf(d.max_abs));
        // Even when any number of differing pixels is allowed.
        EXPECT_FALSE(eng::test::images_match(actual, expected, 1e30f, 1.0, "nan_image"));
    }
    EXPECT_TRUE(eng::test::images_match(expected, expected, 0.0f, 0.0, "same_image"));
}

TEST(TruthScore, ANonFinitePixelMakesEveryScoreNanSoNoRangeCheckPasses) {
    truth::TruthScene t;
    t.name = "synthetic";
    t.indirect = flat(8, 8, 0.2f);
    t.direct = flat(8, 8, 1.0f);
    t.index = flat(8, 8, 1.0f);
    t.regions["all"] = 1;
    // Some variation, so that the correlation is defined.
    t.indirect.at(0, 0)[0] = 0.4f;
    Image ours = t.indirect;
    const truth::Score good = truth::score(ours, t);
    EXPECT_NEAR(good.energy, 1.0, 1e-9);
    EXPECT_NEAR(good.correlation, 1.0, 1e-9);
    ours.at(3, 3)[2] = std::numeric_limits<float>::quiet_NaN();
    const truth::Score bad = truth::score(ours, t);
    EXPECT_EQ(bad.nonfinite, 1u);
    EXPECT_TRUE(std::isnan(bad.energy));
    EXPECT_TRUE(std::isnan(bad.correlation));
    EXPECT_TRUE(std::isnan(bad.regions.at("all").ratio()));
    EXPECT_FALSE(bad.energy >= 0.8 && bad.energy <= 1.25);
}

}  // namespace
