// The core's own binary16 conversions against Imath's (OpenEXR's half type, the reference):
// every half value to float, and floats across the whole range (normals, subnormals, the
// rounding ties, overflow, infinities and NaN) to half.
#include <Imath/half.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "engine/image/image.hpp"

namespace eng::test {
namespace {

TEST(Half, EveryHalfConvertsToTheFloatImathGives) {
    for (uint32_t bits = 0; bits <= 0xffffu; ++bits) {
        const float ours = img::half_to_float(uint16_t(bits));
        const float imath = float(Imath::half(Imath::half::FromBits, uint16_t(bits)));
        if (std::isnan(imath)) {
            ASSERT_TRUE(std::isnan(ours)) << std::hex << bits;
        } else {
            ASSERT_EQ(std::bit_cast<uint32_t>(ours), std::bit_cast<uint32_t>(imath))
                << std::hex << bits;
        }
    }
}

TEST(Half, FloatsRoundToTheHalfImathGivesTiesToEven) {
    size_t checked = 0;
    // Every 2^9-th float bit pattern of both signs (so 2^23 values, all exponents), plus
    // the exact ties (the dropped 13 bits are 0x1000) around every half.
    auto check = [&](uint32_t pattern) {
        const float f = std::bit_cast<float>(pattern);
        const uint16_t ours = img::float_to_half(f);
        const Imath::half imath(f);
        if (std::isnan(f)) {
            ASSERT_TRUE(std::isnan(img::half_to_float(ours))) << std::hex << pattern;
        } else {
            ASSERT_EQ(ours, imath.bits()) << std::hex << pattern << " = " << f;
        }
        ++checked;
    };
    for (uint64_t p = 0; p <= 0xffffffffull; p += 512) check(uint32_t(p));
    for (uint32_t h = 0; h < 0x7c00u; ++h) {
        const uint32_t f = std::bit_cast<uint32_t>(img::half_to_float(uint16_t(h)));
        if (h >= 0x0400u) check(f | 0x1000u);
    }
    check(std::bit_cast<uint32_t>(65519.99f));
    check(std::bit_cast<uint32_t>(65520.0f));
    check(std::bit_cast<uint32_t>(std::numeric_limits<float>::infinity()));
    check(std::bit_cast<uint32_t>(std::numeric_limits<float>::denorm_min()));
    EXPECT_GT(checked, size_t(8) << 20);
}

}  // namespace
}  // namespace eng::test
