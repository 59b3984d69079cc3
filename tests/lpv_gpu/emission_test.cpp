// Emissive surfaces as light sources (lpv/emitters.hpp): an emissive panel over a floor, with the
// sun black, injected by both injections as the CPU reference injects its points, lighting the
// floor under it as the panel's view factor says, linearly in its radiance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "gpu_fixture.hpp"
#include "lpv/cpu_reference.hpp"
#include "lpv/lpv_module.hpp"
#include "lpv_gpu_util.hpp"
#include "samples/renderer.hpp"

namespace eng::test {
namespace {

constexpr float kPi = 3.14159265f;
constexpr float kFloorAlbedo = 0.8f;
constexpr float kHeight = 1.0f, kHalf = 1.0f;  // the panel: 2 m x 2 m, 1 m over the floor
const glm::vec3 kRadiance(1.0f, 0.5f, 0.25f);

// A white floor and a black ceiling 3 m over it (the scene's 3 m height sets its cells: 3/8 m,
// so the panel is 2.7 cells over the floor), and between them a black panel facing down that
// emits `radiance`. The sun is black: the panel is the only light.
scene::Scene panel_over_a_floor(glm::vec3 radiance) {
    scene::Scene s;
    s.name = "panel";
    s.materials.push_back({"floor", glm::vec4(glm::vec3(kFloorAlbedo), 1.0f)});
    s.materials.push_back({"ceiling", glm::vec4(0.0f, 0.0f, 0.0f, 1.0f)});
    scene::Material lamp{"lamp", glm::vec4(0.0f, 0.0f, 0.0f, 1.0f)};
    lamp.emissive = radiance;
    s.materials.push_back(lamp);
    add_quad(s,
             {glm::vec3(-6, 0, 6), glm::vec3(6, 0, 6), glm::vec3(6, 0, -6), glm::vec3(-6, 0, -6)},
             glm::vec3(0, 1, 0), 0);
    add_quad(s,
             {glm::vec3(-6, 3, -6), glm::vec3(6, 3, -6), glm::vec3(6, 3, 6), glm::vec3(-6, 3, 6)},
             glm::vec3(0, -1, 0), 1);
    add_quad(s,
             {glm::vec3(-kHalf, kHeight, -kHalf), glm::vec3(kHalf, kHeight, -kHalf),
              glm::vec3(kHalf, kHeight, kHalf), glm::vec3(-kHalf, kHeight, kHalf)},
             glm::vec3(0, -1, 0), 2);
    scene::DirectionalLight sun;
    sun.direction = glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f));
    sun.irradiance = 0.0f;
    s.lights.push_back(sun);
    s.node_count = uint32_t(s.meshes.size()) + 1;
    return s;
}

// Under the panel, looking straight down at the floor beneath its centre.
scene::Camera camera_under_the_panel() {
    scene::Camera c;
    c.position = glm::vec3(0.0f, 0.9f * kHeight, 0.0f);
    c.forward = glm::vec3(0.0f, -1.0f, 0.0f);
    c.up = glm::vec3(0.0f, 0.0f, -1.0f);
    c.vertical_fov = 0.3f;
    return c;
}

// The view factor from a point to an a x b rectangle parallel to it at distance h, over one of
// the rectangle's corners.
double corner_view_factor(double a, double b, double h) {
    const double x = a / h, y = b / h;
    return (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
            y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y))) /
           (2 * kPi);
}

// The mean of the indirect layer over the middle 16 x 16 pixels; NaN if any is not finite.
glm::dvec3 middle_mean(const img::Image& image) {
    glm::dvec3 sum(0.0);
    for (uint32_t y = image.height / 2 - 8; y < image.height / 2 + 8; ++y) {
        for (uint32_t x = image.width / 2 - 8; x < image.width / 2 + 8; ++x) {
            for (int c = 0; c < 3; ++c) {
                const float v = image.at(x, y)[c];
                sum[c] += std::isfinite(v) ? v : std::nan("");
            }
        }
    }
    return sum / 256.0;
}

class Emission : public GpuTest {};

TEST_F(Emission, APanelLightsTheFloorUnderItAsItsViewFactorSaysInBothInjections) {
    const scene::Scene s = panel_over_a_floor(kRadiance);
    // The floor under the panel's centre sees four corners' worth of it: 0.554 of the sky.
    const double view_factor = 4 * corner_view_factor(kHalf, kHalf, kHeight);
    const glm::dvec3 expected = double(kFloorAlbedo) * glm::dvec3(kRadiance) * view_factor;
    glm::dvec3 first(0.0);
    for (lpv::Injection injection : lpv::all_injections()) {
        SCOPED_TRACE(lpv::to_string(injection));
        samples::Renderer r(context(), s);
        r.settings.width = 48;
        r.settings.height = 48;
        r.settings.lpv.injection = injection;
        r.render(camera_under_the_panel(), s.lights[0], {"indirect"});
        const glm::dvec3 got = middle_mean(r.layer("indirect"));
        std::printf(
            "%s injection: the floor under the panel gets (%.4f, %.4f, %.4f), %.3f of the "
            "expected %.4f in red; %zu emitter points in the finest cascade at %.3f m\n",
            lpv::to_string(injection), got.r, got.g, got.b, got.r / expected.r, expected.r,
            r.lpv().emitter_points(0).size(), r.lpv().emitter_spacing(0));
        // The transport 2.7 cells from its source is within a few tenths of the form factor
        // (tests/lpv/transport_test.cpp); the band for every truth scene.
        EXPECT_GT(got.r / expected.r, 0.75);
        EXPECT_LT(got.r / expected.r, 1.33);
        // The panel's colour, untouched by the volume scale (pi times its peak radiance).
        EXPECT_NEAR(got.g / got.r, 0.5, 0.01);
        EXPECT_NEAR(got.b / got.r, 0.25, 0.01);
        EXPECT_FLOAT_EQ(r.lpv().volume_scale(), kPi * kRadiance.r);
        if (first.r == 0.0) first = got;
        // Both injections put the same points in the same cells (the graphics one blends them
        // into the 16-bit volumes, rounding at every point that a cell adds: 0.2 %).
        EXPECT_NEAR(got.r / first.r, 1.0, 5e-3);
    }
}

TEST_F(Emission, TheLightIsLinearInTheRadianceToThePhysicalUnitsLimit) {
    // Twice the radiance, and the 16-bit frame's largest (65504 W/(m^2 sr), a surface as bright
    // as 10 suns): the volumes hold the same numbers relative to the volume scale.
    const auto indirect = [&](glm::vec3 radiance) {
        const scene::Scene s = panel_over_a_floor(radiance);
        samples::Renderer r(context(), s);
        r.settings.width = 48;
        r.settings.height = 48;
        r.render(camera_under_the_panel(), s.lights[0], {"indirect"});
        return middle_mean(r.layer("indirect"));
    };
    const glm::dvec3 one = indirect(kRadiance);
    const glm::dvec3 two = indirect(2.0f * kRadiance);
    const float peak = eng::scene::kMaxEmission;
    const glm::dvec3 bright = indirect(glm::vec3(peak, 0.5f * peak, 0.25f * peak));
    ASSERT_GT(one.r, 0.0);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(two[c] / one[c], 2.0, 2e-3) << c;
        EXPECT_NEAR(bright[c] / one[c], peak, 2e-3 * peak) << c;
    }
}

// The injected volumes of the frame, cascade by cascade, as CPU grids.
std::vector<lpv::ShGrid> injected(samples::Renderer& r) {
    const std::vector<lpv::CascadeGrid>& cascades = r.lpv().cascades();
    const int n = int(r.settings.lpv.grid), count = int(cascades.size());
    std::vector<lpv::ShGrid> out;
    for (const lpv::CascadeGrid& g : cascades) out.emplace_back(n, g.cell_size, g.origin);
    const char* names[] = {"lpv.injected.r", "lpv.injected.g", "lpv.injected.b", "lpv.injected.m"};
    for (int v = 0; v < 4; ++v) {
        const rg::ImageReadback& rb = r.readback(names[v]);
        std::vector<glm::vec4> texels(rb.size() / sizeof(glm::vec4));
        std::memcpy(texels.data(), rb.data(), texels.size() * sizeof(glm::vec4));
        EXPECT_EQ(texels.size(), size_t(n) * n * n * count);
        if (texels.size() != size_t(n) * n * n * count) return {};
        for (int c = 0; c < count; ++c) {
            std::vector<glm::vec4>& cells = *out[size_t(c)].channels()[size_t(v)];
            for (int z = 0; z < n; ++z) {
                for (int y = 0; y < n; ++y) {
                    for (int x = 0; x < n; ++x) {
                        cells[size_t(x + n * (y + n * z))] =
                            texels[size_t(c * n + x + n * count * (y + n * z))];
                    }
                }
            }
        }
    }
    return out;
}

TEST_F(Emission, EveryInjectionPutsTheEmittersPointsWhereTheCpuReferenceDoesInEveryCascade) {
    const scene::Scene s = panel_over_a_floor(kRadiance);
    struct Run {
        const char* variant;
        lpv::Atomics atomics;
    };
    for (const Run run : {Run{"compute-gather", lpv::Atomics::Float},
                          Run{"compute-gather", lpv::Atomics::FixedPoint},
                          Run{"graphics-gather", lpv::Atomics::Auto}}) {
        SCOPED_TRACE(std::string(run.variant) +
                     (run.atomics == lpv::Atomics::FixedPoint ? " (fixed point)" : ""));
        samples::Renderer r(context(), s);
        r.settings.width = 32;
        r.settings.height = 32;
        r.settings.lpv.format = lpv::VolumeFormat::Float32;
        r.settings.lpv.atomics = run.atomics;
        lpv::apply_variant(r.settings.lpv, run.variant);
        r.render(camera_under_the_panel(), s.lights[0],
                 {"lpv.injected.r", "lpv.injected.g", "lpv.injected.b", "lpv.injected.m"});
        const std::vector<lpv::ShGrid> gpu = injected(r);
        ASSERT_EQ(gpu.size(), 4u);
        for (uint32_t c = 0; c < gpu.size(); ++c) {
            // The cascade's points, at half its cell, in the volumes' units: relative to the
            // volume scale.
            std::vector<lpv::Vpl> points = r.lpv().emitter_points(c);
            ASSERT_GT(points.size(), c < 3 ? 30u : 7u) << c;
            EXPECT_FLOAT_EQ(r.lpv().emitter_spacing(c), 0.5f * gpu[c].cell_size);
            for (lpv::Vpl& p : points) p.flux /= r.lpv().volume_scale();
            lpv::ShGrid cpu(gpu[c].n, gpu[c].cell_size, gpu[c].origin);
            lpv::inject_vpls(cpu, points);
            const double error = relative_error(gpu[c], cpu);
            std::printf("%s%s cascade %u: injected emitters vs the CPU reference %.3g\n",
                        run.variant, run.atomics == lpv::Atomics::FixedPoint ? " fixed" : "", c,
                        error);
            EXPECT_LT(error, 1e-4) << "cascade " << c;
            EXPECT_GT(lpv::total_flux(cpu).r, 0.0f) << "every cascade holds the panel";
        }
    }
}

}  // namespace
}  // namespace eng::test
