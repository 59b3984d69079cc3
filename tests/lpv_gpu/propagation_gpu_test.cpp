// Every propagation variant against the CPU reference on a 32^3 volume with random VPLs and a
// random geometry volume, after 1, 8 and 32 iterations.
//
// Tolerance, per coefficient: |gpu - cpu| <= 1e-4 |cpu| + 1e-6 (the volume's largest coefficient),
// so that dim cells are checked too (a tolerance relative to the largest coefficient alone would
// pass a dim cell that is all wrong). Both sides compute in single precision; the GPU sums the
// same terms in another order (and with atomics in a varying one), so each addition may round
// differently: ~1e-7 relative per add, a few hundred adds per cell per iteration, errors that
// partly cancel, and 32 iterations that feed each one into the next give a worst case of a few
// 1e-5 of a coefficient; cells where terms of both signs cancel (the linear band) are covered by
// the absolute floor. Any mistake in the maths (a face, a solid angle, a coverage texel, a
// missing iteration) shows as an error of 1e-2 or more. A NaN fails.
//
// The fixed-point path (no float atomics) rounds every add to a step of F kStepGrowth^K / 2^30
// (F: the cascade's total flux; the scale keeps 2x headroom for K iterations, see
// LpvModule::set_frame): an absolute error, up to 30 steps per cell and iteration, fed forward.
// Relative to this volume's largest coefficient (~F/1500) that is 1e-3 for K <= 32 (measured
// 2e-6, 2e-5 and 6e-5 at K = 1, 8, 32; with the uncompensated steps' 1.141^K headroom it was 7e-3
// at K = 32).
#include <gtest/gtest.h>

#include <cstdio>

#include "gpu_fixture.hpp"
#include "lpv_gpu_util.hpp"

namespace eng::test {
namespace {

// Sets the module's propagator to `variant` and returns its node's name: "compute-scatter-int"
// is the fixed-point path of devices without float atomics (compute scatter, its scale from the
// volume's flux).
std::string use_variant(lpv::LpvModule& module, const std::string& variant, const RandomVolume& v) {
    std::string node = variant;
    if (variant == "compute-scatter-int") {
        node = "compute-scatter";
        module.settings.atomics = lpv::Atomics::FixedPoint;
        const glm::vec3 f = lpv::total_flux(v.injected);
        module.settings.max_flux = std::max({f.r, f.g, f.b});
    }
    module.settings.propagator = lpv::parse_propagator(node);
    return node;
}

class Propagation : public GpuTest,
                    public ::testing::WithParamInterface<std::tuple<std::string, int>> {};

TEST_P(Propagation, MatchesTheCpuReference) {
    const auto& [variant, iterations] = GetParam();
    mod::Registry registry;
    auto& module = registry.add<lpv::LpvModule>(context());
    module.settings.propagations = uint32_t(iterations);
    const RandomVolume v = random_volume(32, 7);
    const std::string node = use_variant(module, variant, v);
    const lpv::ShGrid gpu = run_propagation(context(), pipelines(), module, registry, node, v);
    const lpv::ShGrid cpu = lpv::propagate(v.injected, v.gv, iterations, true);
    const double error = relative_error(gpu, cpu);
    RecordProperty("relative_error", std::to_string(error));
    const double largest = largest_coefficient(cpu);
    const bool fixed = variant == "compute-scatter-int";
    const double per_coefficient = fixed ? coefficient_error(gpu, cpu, 1e-3 * largest, 1e-3)
                                         : coefficient_error(gpu, cpu, 1e-6 * largest, 1e-4);
    std::printf("%s, %d iterations: relative error %.3g, per coefficient %.3g of the tolerance\n",
                variant.c_str(), iterations, error, per_coefficient);
    EXPECT_LT(error, fixed ? 1e-3 : 1e-4) << variant << " after " << iterations << " iterations";
    EXPECT_LE(per_coefficient, 1.0) << variant << " after " << iterations << " iterations";
    // The volume really holds propagated light (not only the injected one).
    EXPECT_GT(lpv::total_flux(cpu).r, 1.5f * lpv::total_flux(v.injected).r);
}

// A few VPLs in a large volume: most of it stays dark for many iterations, so the gather's active
// tiles (propagate_gather.comp: tiles whose sources are all dark skip their work) are mostly
// skipped. Skipping must not change a coefficient (a tile that looked only at itself, not at its
// 6 neighbours, fails here by 9000x the tolerance).
class SparseLight : public Propagation {};

TEST_P(SparseLight, MatchesTheCpuReference) {
    const auto& [variant, iterations] = GetParam();
    mod::Registry registry;
    auto& module = registry.add<lpv::LpvModule>(context());
    module.settings.propagations = uint32_t(iterations);
    module.settings.propagator = lpv::parse_propagator(variant);
    const RandomVolume v = random_volume(32, 11, 3, 400);
    const lpv::ShGrid gpu = run_propagation(context(), pipelines(), module, registry, variant, v);
    const lpv::ShGrid cpu = lpv::propagate(v.injected, v.gv, iterations, true);
    size_t dark = 0;
    for (const glm::vec4& c : cpu.r) dark += c == glm::vec4(0.0f) ? 1 : 0;
    const double per_coefficient =
        coefficient_error(gpu, cpu, 1e-6 * largest_coefficient(cpu), 1e-4);
    std::printf(
        "%s, sparse, %d iterations: %.0f %% of the cells dark, per coefficient %.3g of "
        "the tolerance\n",
        variant.c_str(), iterations, 100.0 * double(dark) / double(cpu.r.size()), per_coefficient);
    EXPECT_LE(per_coefficient, 1.0) << variant << " after " << iterations << " iterations";
    if (iterations <= 8) {
        EXPECT_GT(dark, cpu.r.size() / 2) << "the volume should be mostly dark";
    }
    EXPECT_GT(lpv::total_flux(cpu).r, 1.5f * lpv::total_flux(v.injected).r);
}

// The other propagation steps (Settings::propagation) in every variant, 8 iterations: the
// standard step, and the direction-preserving one, whose bundles the gather forms may not
// precompensate (propagate.glsl).
class Modes : public GpuTest,
              public ::testing::WithParamInterface<std::tuple<std::string, lpv::Propagation>> {};

TEST_P(Modes, MatchTheCpuReference) {
    const auto& [variant, propagation] = GetParam();
    constexpr int iterations = 8;
    mod::Registry registry;
    auto& module = registry.add<lpv::LpvModule>(context());
    module.settings.propagations = uint32_t(iterations);
    module.settings.propagation = propagation;
    const RandomVolume v = random_volume(32, 5);
    const std::string node = use_variant(module, variant, v);
    const lpv::ShGrid gpu = run_propagation(context(), pipelines(), module, registry, node, v);
    const auto mode = propagation == lpv::Propagation::Standard
                          ? lpv::PropagationMode::standard
                          : lpv::PropagationMode::direction_preserving;
    const lpv::ShGrid cpu =
        lpv::propagate(v.injected, v.gv, iterations, true, lpv::PropagationForm::gather, mode);
    const bool fixed = variant == "compute-scatter-int";
    const double largest = largest_coefficient(cpu);
    const double per_coefficient = fixed ? coefficient_error(gpu, cpu, 1e-3 * largest, 1e-3)
                                         : coefficient_error(gpu, cpu, 1e-6 * largest, 1e-4);
    EXPECT_LE(per_coefficient, 1.0) << variant;
    // And the step is not the default's: the volumes differ from the pencil step's by far more.
    const lpv::ShGrid pencil = lpv::propagate(v.injected, v.gv, iterations, true);
    EXPECT_GT(relative_error(pencil, cpu), 1e-2);
}

INSTANTIATE_TEST_SUITE_P(
    Variants, Modes,
    ::testing::Combine(
        ::testing::Values("compute-gather", "compute-scatter", "compute-scatter-int",
                          "compute-scatter-slots", "graphics-gather", "graphics-scatter"),
        ::testing::Values(lpv::Propagation::Standard, lpv::Propagation::DirectionPreserving)),
    [](const ::testing::TestParamInfo<std::tuple<std::string, lpv::Propagation>>& param) {
        std::string variant = std::get<0>(param.param);
        std::replace(variant.begin(), variant.end(), '-', '_');
        return variant + (std::get<1>(param.param) == lpv::Propagation::Standard
                              ? "_standard"
                              : "_direction_preserving");
    });

std::string name(const ::testing::TestParamInfo<std::tuple<std::string, int>>& info) {
    std::string variant = std::get<0>(info.param);
    std::replace(variant.begin(), variant.end(), '-', '_');
    return variant + "_" + std::to_string(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(
    Variants, Propagation,
    ::testing::Combine(::testing::Values("compute-gather", "compute-scatter", "compute-scatter-int",
                                         "compute-scatter-slots", "graphics-gather",
                                         "graphics-scatter"),
                       ::testing::Values(1, 8, 32)),
    name);
INSTANTIATE_TEST_SUITE_P(Variants, SparseLight,
                         ::testing::Combine(::testing::Values("compute-gather", "compute-scatter",
                                                              "compute-scatter-slots",
                                                              "graphics-gather",
                                                              "graphics-scatter"),
                                            ::testing::Values(1, 8, 32)),
                         name);

}  // namespace
}  // namespace eng::test

namespace eng::test {
namespace {

class DefaultFormat : public GpuTest, public ::testing::WithParamInterface<std::string> {
protected:
    // Runs the variant over `cascades` (side by side in one volume) for `iterations` in `format`
    // and expects every cascade within rtol |cpu| + atol (its largest coefficient) of the CPU
    // reference, run on each cascade alone, with its light really propagated.
    void expect_cascades_match(lpv::VolumeFormat format, uint32_t iterations,
                               const std::vector<RandomVolume>& cascades, double atol, double rtol,
                               const char* what) {
        const std::string variant = GetParam();
        mod::Registry registry;
        auto& module = registry.add<lpv::LpvModule>(context());
        module.settings.propagations = iterations;
        module.settings.format = format;
        const std::vector<lpv::ShGrid> gpu =
            run_propagation(context(), pipelines(), module, registry, variant, cascades);
        for (size_t c = 0; c < cascades.size(); ++c) {
            const lpv::ShGrid cpu =
                lpv::propagate(cascades[c].injected, cascades[c].gv, int(iterations), true);
            const double error =
                coefficient_error(gpu[c], cpu, atol * largest_coefficient(cpu), rtol);
            std::printf(
                "%s, %s, cascade %zu: relative error %.3g, per coefficient %.3g of the "
                "tolerance\n",
                variant.c_str(), what, c, relative_error(gpu[c], cpu), error);
            EXPECT_LE(error, 1.0) << variant << " cascade " << c;
            EXPECT_GT(lpv::total_flux(cpu).r, 1.5f * lpv::total_flux(cascades[c].injected).r);
        }
    }
};

std::string variant_name(const ::testing::TestParamInfo<std::string>& param) {
    std::string v = param.param;
    std::replace(v.begin(), v.end(), '-', '_');
    return v;
}

TEST_P(DefaultFormat, TwoCascadesInHalfFloatMatchTheCpuReference) {
    // The defaults: f16 volumes, 16 propagations, and more than one cascade side by side (the
    // cascades must not leak into each other across their shared X boundary). The CPU reference
    // runs in f32 on each cascade alone. f16 stores every iteration's volume and the accumulation
    // with an 11-bit significand: ~2.4e-4 relative per store, compounded through 16 iterations
    // of sums that mostly add; stated tolerance per coefficient 1e-2 |cpu| + 1e-3 (the largest
    // coefficient): measured at most 0.78 of it (gathers), 0.10 (compute scatter, whose
    // iterations stay in f32 buffers). Graphics scatter blends up to 6 contributions per cell
    // and iteration into f16 targets, each rounded to the target's precision (adds below half
    // an ulp of the running sum are lost): up to 6 x 16 roundings of 2^-11 (4.7 %); 8e-2 |cpu|
    // (measured 0.58 of it).
    const bool scatter = GetParam() == "graphics-scatter";
    expect_cascades_match(lpv::VolumeFormat::Float16, 16,
                          {random_volume(16, 3, 600, 600), random_volume(16, 4, 600, 600)}, 1e-3,
                          scatter ? 8e-2 : 1e-2, "f16, 16 iterations");
}

// A grid that is not a multiple of the 8x8x1 tiles, two cascades side by side: the last tiles of
// each row and column are partial, and one tile spans both cascades. The propagators list, seed
// and draw such tiles (a graphics tile's quad is clipped at the image's edge, a scatter's points
// past it are dark), and none may read or write past the volume or across a cascade. f32, so that
// the tolerance is the f32 test's.
TEST_P(DefaultFormat, AGridOfPartialTilesMatchesTheCpuReference) {
    expect_cascades_match(lpv::VolumeFormat::Float32, 8,
                          {random_volume(12, 21, 300, 300), random_volume(12, 22, 300, 300)}, 1e-6,
                          1e-4, "12^3 x 2, 8 iterations");
}

INSTANTIATE_TEST_SUITE_P(Variants, DefaultFormat,
                         ::testing::Values("compute-gather", "compute-scatter", "graphics-gather",
                                           "graphics-scatter"),
                         variant_name);

}  // namespace
}  // namespace eng::test

namespace eng::test {
namespace {

class LargeVolume : public GpuTest {};

TEST_F(LargeVolume, MoreTilesThanOneDispatchRowMayCountStillMatchTheCpuReference) {
    // Two cascades of 128^3: 65536 tiles of 8x8x1, one more than a dispatch's x may count, so
    // the iteration's tile list runs in rows (LPV_TILE_ROW). Sparse light: a few VPLs in each.
    const std::vector<RandomVolume> cascades = {random_volume(128, 5, 4, 0),
                                                random_volume(128, 6, 4, 0)};
    mod::Registry registry;
    auto& module = registry.add<lpv::LpvModule>(context());
    module.settings.propagations = 2;
    module.settings.format = lpv::VolumeFormat::Float16;
    const std::vector<lpv::ShGrid> gpu =
        run_propagation(context(), pipelines(), module, registry, "compute-gather", cascades);
    for (size_t c = 0; c < cascades.size(); ++c) {
        const lpv::ShGrid cpu = lpv::propagate(cascades[c].injected, cascades[c].gv, 2, true);
        EXPECT_LE(coefficient_error(gpu[c], cpu, 1e-3 * largest_coefficient(cpu), 1e-2), 1.0)
            << "cascade " << c;
        EXPECT_GT(lpv::total_flux(cpu).r, 1.5f * lpv::total_flux(cascades[c].injected).r);
    }
    // The scatter's buffers (64 bytes a cell) are larger than lavapipe lets a shader see: a
    // named error, not a validation error or a wrong image.
    if (context().info().limits.maxStorageBufferRange < 2ull * 128 * 128 * 128 * 64) {
        mod::Registry scatter_registry;
        auto& scatter = scatter_registry.add<lpv::LpvModule>(context());
        scatter.settings = module.settings;
        scatter.settings.propagator = lpv::Propagator::ComputeScatter;
        try {
            (void)run_propagation(context(), pipelines(), scatter, scatter_registry,
                                  "compute-scatter", cascades);
            FAIL() << "the scatter should refuse its buffers";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("maxStorageBufferRange"), std::string::npos)
                << e.what();
        }
    }
}

}  // namespace
}  // namespace eng::test
