// The stored expected image of the Cornell box's direct light is what the CPU reference tracer
// computes (so the stored file cannot silently drift from the reference it claims to be).
// Regenerate with: UPDATE_REFERENCE_IMAGES=1 ctest -R StoredExpected
#include <gtest/gtest.h>

#include <cstdlib>

#include "engine/image/image_files.hpp"
#include "engine/scene/builtin.hpp"
#include "gpu_fixture.hpp"
#include "image_compare.hpp"
#include "reference_tracer.hpp"

namespace eng::test {
namespace {

TEST(DirectReference, StoredExpectedImageIsTheTracersOutput) {
    const scene::Scene cornell = scene::cornell_box();
    ReferenceTracer tracer(cornell);
    const img::Image traced = tracer.direct(cornell.cameras.at(0), cornell.lights.at(0), 160, 120);
    const std::filesystem::path stored =
        std::filesystem::path(TEST_DATA_DIR) / "cornell_direct_160x120.exr";
    if (std::getenv("UPDATE_REFERENCE_IMAGES")) {
        img::write_exr(stored, traced);
        img::write_png(stored.parent_path() / "cornell_direct_160x120.png", traced);
    }
    ASSERT_TRUE(std::filesystem::exists(stored))
        << stored << " is missing; run with UPDATE_REFERENCE_IMAGES=1";
    EXPECT_TRUE(images_match(traced, img::read_exr(stored), 1e-3f, 0.0, "stored_reference"));
    // And it shows the scene: sunlit floor, coloured walls lit by nothing but the patch.
    EXPECT_GT(img::mean(traced).r, 0.01);
}

}  // namespace
}  // namespace eng::test
