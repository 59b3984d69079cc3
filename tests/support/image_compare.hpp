#pragma once
// Image assertions: compares against an expected image with a tolerance; on failure writes the
// actual image, the expected one and their difference (EXR and PNG) to the test's output folder.
#include <gtest/gtest.h>

#include <string>

#include "engine/image/image.hpp"

namespace eng::test {

// Passes when at most `max_fraction_over` of the pixels differ by more than `tolerance` in any
// RGB channel and none differs by a NaN or an infinity.
::testing::AssertionResult images_match(const img::Image& actual, const img::Image& expected,
                                        float tolerance, double max_fraction_over,
                                        const std::string& name);

}  // namespace eng::test
