#include "image_compare.hpp"

#include "engine/image/image_files.hpp"
#include "gpu_fixture.hpp"

namespace eng::test {

::testing::AssertionResult images_match(const img::Image& actual, const img::Image& expected,
                                        float tolerance, double max_fraction_over,
                                        const std::string& name) {
    if (actual.width != expected.width || actual.height != expected.height) {
        return ::testing::AssertionFailure()
               << name << ": size " << actual.width << "x" << actual.height << " vs expected "
               << expected.width << "x" << expected.height;
    }
    const img::Difference d = img::compare(actual, expected, tolerance);
    if (d.nonfinite == 0 && d.fraction_over <= max_fraction_over) {
        return ::testing::AssertionSuccess();
    }
    const auto dir = output_dir();
    img::write_exr(dir / (name + ".actual.exr"), actual);
    img::write_exr(dir / (name + ".expected.exr"), expected);
    img::write_exr(dir / (name + ".diff.exr"), d.diff);
    img::write_png(dir / (name + ".diff.png"), d.diff, {10.0f, img::ToneMap::Clamp});
    return ::testing::AssertionFailure()
           << name << ": " << d.pixels_over << " pixels (" << d.fraction_over * 100.0
           << "%) differ by more than " << tolerance << " (allowed " << max_fraction_over * 100.0
           << "%); max " << d.max_abs << ", mean " << d.mean_abs << ", " << d.nonfinite
           << " not finite; images written to " << dir.string();
}

}  // namespace eng::test
