// Graphics injection (lpv.inject.graphics: points with additive / MAX blending) against compute
// injection (lpv.inject.compute: atomics) on the Cornell box, through the whole frame of
// samples::Renderer (direct G-buffer, RSM, injection, propagation, resolve), f32 volumes (and
// once f16, the default, with its own tolerance).
//
// Both sides evaluate the same maths in single precision on the same VPLs and surfels; only the
// order of the additions differs (float atomics against blending in primitive order), so the
// injected SH agree to rounding: relative to the largest coefficient, 1e-4 (as the propagation
// tests). The GV is a per-coefficient maximum, which does not depend on the order: the same
// values, once the graphics path's empty sentinel (LPV_GV_EMPTY, MAX's identity) and the compute
// path's empty 0 are both mapped to 0. The accumulated light of the graphics variants, which
// starts from these volumes, matches the compute variant's to the same tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "engine/scene/builtin.hpp"
#include "gpu_fixture.hpp"
#include "samples/renderer.hpp"

namespace eng::test {
namespace {

const std::vector<std::string> kSh = {"lpv.injected.r", "lpv.injected.g", "lpv.injected.b"};
const std::vector<std::string> kAccum = {"lpv.accum.r", "lpv.accum.g", "lpv.accum.b"};
const std::string kGv = "lpv.gv";

struct Frame {
    std::vector<glm::vec4> sh[3], gv, accum[3];
};

std::vector<glm::vec4> cells(const rg::ImageReadback& rb) {
    std::vector<glm::vec4> out(rb.size() / sizeof(glm::vec4));
    std::memcpy(out.data(), rb.data(), out.size() * sizeof(glm::vec4));
    return out;
}

// The frame's volumes with GI variant `variant` (graphics-* inject with lpv.inject.graphics,
// compute-* with lpv.inject.compute).
Frame render(samples::Renderer& r, const scene::Scene& s, const std::string& variant) {
    r.settings.lpv.variant = variant;
    std::vector<std::string> capture = kSh;
    capture.push_back(kGv);
    capture.insert(capture.end(), kAccum.begin(), kAccum.end());
    r.render(s.cameras[0], s.lights[0], capture);
    Frame f;
    for (int c = 0; c < 3; ++c) {
        f.sh[c] = cells(r.readback(kSh[c]));
        f.accum[c] = cells(r.readback(kAccum[c]));
    }
    f.gv = cells(r.readback(kGv));
    return f;
}

// max |a - b| over every coefficient, divided by max |b|.
double relative_error(const std::vector<glm::vec4>* a, const std::vector<glm::vec4>* b,
                      int channels) {
    double diff = 0, ref = 0;
    for (int c = 0; c < channels; ++c) {
        EXPECT_EQ(a[c].size(), b[c].size());
        for (size_t i = 0; i < a[c].size() && i < b[c].size(); ++i) {
            for (int k = 0; k < 4; ++k) {
                diff = std::max(diff, double(std::abs(a[c][i][k] - b[c][i][k])));
                ref = std::max(ref, double(std::abs(b[c][i][k])));
            }
        }
    }
    return ref > 0 ? diff / ref : diff;
}

// lpv_gv_value's rule for the graphics path's empty cells (LPV_GV_EMPTY = -32768).
bool gv_empty(const glm::vec4& v) {
    return v.x <= -16384.0f;
}

// A 160x120 frame with volumes in `format`.
void small_frame(samples::Renderer& r, lpv::VolumeFormat format) {
    r.settings.width = 160;
    r.settings.height = 120;
    r.settings.lpv.format = format;
}

class Injection : public GpuTest {};

TEST_F(Injection, GraphicsInjectsTheCornellBoxLikeCompute) {
    const scene::Scene cornell = scene::cornell_box();
    samples::Renderer r(context(), cornell);
    small_frame(r, lpv::VolumeFormat::Float32);
    const Frame compute = render(r, cornell, "compute-gather");
    const Frame graphics = render(r, cornell, "graphics-gather");

    const double sh_error = relative_error(graphics.sh, compute.sh, 3);
    // Empty GV cells: 0 from compute, the sentinel from graphics; compared as 0.
    std::vector<glm::vec4> gv_graphics = graphics.gv;
    size_t occupied_graphics = 0, occupied_compute = 0, sentinel_in_compute = 0;
    for (glm::vec4& v : gv_graphics) {
        if (gv_empty(v)) {
            v = glm::vec4(0.0f);
        } else {
            ++occupied_graphics;
        }
    }
    for (const glm::vec4& v : compute.gv) {
        if (v != glm::vec4(0.0f)) ++occupied_compute;
        if (gv_empty(v)) ++sentinel_in_compute;
    }
    const double gv_error = relative_error(&gv_graphics, &compute.gv, 1);
    double dc = 0;
    for (const glm::vec4& v : compute.sh[0]) dc += v.x;
    std::printf(
        "injection graphics vs compute: SH relative error %.3g, GV relative error %.3g; GV cells "
        "occupied %zu (graphics) / %zu (compute) of %zu; red DC sum %.4g\n",
        sh_error, gv_error, occupied_graphics, occupied_compute, compute.gv.size(), dc);
    RecordProperty("sh_relative_error", std::to_string(sh_error));
    RecordProperty("gv_relative_error", std::to_string(gv_error));
    // The volumes really hold something: light and blockers in many cells.
    EXPECT_GT(dc, 0.0);
    EXPECT_GT(occupied_compute, 100u);
    EXPECT_EQ(sentinel_in_compute, 0u);
    EXPECT_EQ(occupied_graphics, occupied_compute);
    EXPECT_LT(sh_error, 1e-4);
    EXPECT_LT(gv_error, 1e-6);

    // The camera's surfels (draw 2) matter here: without them the GV differs, so the parity
    // above covers them too.
    r.settings.lpv.camera_gv = false;
    const Frame rsm_only = render(r, cornell, "compute-gather");
    size_t differ = 0;
    for (size_t i = 0; i < compute.gv.size(); ++i) differ += rsm_only.gv[i] != compute.gv[i];
    std::printf("GV cells changed by the camera's surfels: %zu\n", differ);
    EXPECT_GT(differ, 10u);
}

TEST_F(Injection, FixedPointAtomicsInjectLikeFloatAtomics) {
    // The path of devices without float atomics: every add is rounded to the fixed-point step,
    // max_flux / 2^29 per coefficient at most (LpvModule::set_frame), while a cell's largest
    // coefficient is a good fraction of the flux of the VPLs it holds: relative to the largest,
    // far below 1e-4 per add, and a few hundred adds per cell.
    const scene::Scene cornell = scene::cornell_box();
    samples::Renderer r(context(), cornell);
    small_frame(r, lpv::VolumeFormat::Float32);
    const Frame floats = render(r, cornell, "compute-scatter");
    r.settings.lpv.integer_atomics = true;
    const Frame fixed = render(r, cornell, "compute-scatter");
    const double sh = relative_error(fixed.sh, floats.sh, 3);
    const double accum = relative_error(fixed.accum, floats.accum, 3);
    std::printf("fixed point vs float atomics: injected %.3g, accumulated %.3g (relative)\n", sh,
                accum);
    EXPECT_LT(sh, 1e-4);
    EXPECT_LT(accum, 1e-3);
    EXPECT_EQ(fixed.gv, floats.gv);  // the GV's max never used float atomics
}

TEST_F(Injection, GraphicsVariantsLightTheCornellBoxLikeCompute) {
    // The whole graphics GI (injection + propagation) against the compute one, on the frame.
    const scene::Scene cornell = scene::cornell_box();
    samples::Renderer r(context(), cornell);
    small_frame(r, lpv::VolumeFormat::Float32);
    const Frame compute = render(r, cornell, "compute-gather");
    for (const std::string variant : {"graphics-gather", "graphics-scatter"}) {
        const Frame graphics = render(r, cornell, variant);
        const double error = relative_error(graphics.accum, compute.accum, 3);
        std::printf("%s vs compute-gather, %u propagations: accumulation relative error %.3g\n",
                    variant.c_str(), r.settings.lpv.propagations, error);
        EXPECT_LT(error, 1e-4) << variant;
    }
}

TEST_F(Injection, HalfFloatVolumesAreBlendedWithinHalfPrecision) {
    // f16 volumes (the default): every blended add rounds to f16 (11-bit significand), where the
    // compute injection sums in f32 buffers and rounds once, so the graphics path differs by the
    // rounding of its partial sums, up to 2^-12 of a cell's value per VPL landing in it (measured
    // on lavapipe: 6e-5 of the largest coefficient). 2e-3 leaves 30x headroom and still catches a
    // lost or doubled VPL.
    const scene::Scene cornell = scene::cornell_box();
    samples::Renderer r(context(), cornell);
    small_frame(r, lpv::VolumeFormat::Float16);
    std::vector<std::string> capture = kSh;
    capture.push_back(kGv);
    auto half_frame = [&](const std::string& variant) {
        r.settings.lpv.variant = variant;
        r.render(cornell.cameras[0], cornell.lights[0], capture);
        Frame f;
        auto read = [&](const std::string& layer) {
            const auto& rb = r.readback(layer);
            std::vector<glm::vec4> out(rb.size() / 8);
            const auto* bits = static_cast<const uint16_t*>(rb.data());
            for (size_t i = 0; i < out.size(); ++i)
                for (int k = 0; k < 4; ++k) out[i][k] = img::half_to_float(bits[i * 4 + k]);
            return out;
        };
        for (int c = 0; c < 3; ++c) f.sh[c] = read(kSh[c]);
        f.gv = read(kGv);
        return f;
    };
    const Frame compute = half_frame("compute-gather");
    const Frame graphics = half_frame("graphics-scatter");
    const double error = relative_error(graphics.sh, compute.sh, 3);
    std::printf("f16 injection graphics vs compute: SH relative error %.3g\n", error);
    EXPECT_LT(error, 2e-3);
}

}  // namespace
}  // namespace eng::test
