// Translucency (Settings::translucency): the light a sunlit translucent sheet passes to the wall
// behind it against the view factor of the sheet's far side, tinted by its transmission colour,
// and nothing of it when off.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gpu_fixture.hpp"
#include "lpv/lpv_module.hpp"
#include "lpv_gpu_util.hpp"
#include "samples/renderer.hpp"

namespace eng::test {
namespace {

constexpr float kPi = 3.14159265f;
constexpr float kWallAlbedo = 0.8f, kGap = 2.0f, kHalf = 2.0f;  // the sheet: 4 m x 4 m, 2 m off
constexpr float kTransmission = 0.6f;
const glm::vec3 kTint(1.0f, 0.5f, 0.1f);

// A white wall facing +Z at z = 0 on black ground, and kGap in front of it a square translucent
// sheet facing the sun (travelling towards -Z, 30 degrees down), whose shadow covers the whole
// wall: the sheet's far side is the only light the wall gets (the emitter mask, which weighs
// every emitter in a cell together, would otherwise count other light differently with it).
scene::Scene sheet_before_a_wall() {
    scene::Scene s;
    s.name = "sheet";
    s.materials.push_back({"ground", glm::vec4(0.0f, 0.0f, 0.0f, 1.0f)});
    s.materials.push_back({"wall", glm::vec4(glm::vec3(kWallAlbedo), 1.0f)});
    scene::Material sheet{"sheet", glm::vec4(0.5f, 0.5f, 0.5f, 1.0f)};
    sheet.transmission = kTransmission;
    sheet.transmission_color = kTint;
    s.materials.push_back(sheet);
    const auto quad = [&](std::array<glm::vec3, 4> c, glm::vec3 n, uint32_t material) {
        add_quad(s, c, n, material);
    };
    quad({glm::vec3(-12, 0, 12), glm::vec3(12, 0, 12), glm::vec3(12, 0, -4), glm::vec3(-12, 0, -4)},
         glm::vec3(0, 1, 0), 0);
    quad({glm::vec3(-kHalf, 0, 0), glm::vec3(kHalf, 0, 0), glm::vec3(kHalf, 3.5f, 0),
          glm::vec3(-kHalf, 3.5f, 0)},
         glm::vec3(0, 0, 1), 1);
    const float y = 3.0f;
    quad({glm::vec3(-kHalf, y - kHalf, kGap), glm::vec3(kHalf, y - kHalf, kGap),
          glm::vec3(kHalf, y + kHalf, kGap), glm::vec3(-kHalf, y + kHalf, kGap)},
         glm::vec3(0, 0, 1), 2);
    scene::DirectionalLight sun;
    sun.direction = glm::normalize(glm::vec3(0.0f, -std::sin(kPi / 6), -std::cos(kPi / 6)));
    s.lights.push_back(sun);
    s.node_count = uint32_t(s.meshes.size()) + 1;
    return s;
}

class Translucency : public GpuTest {};

TEST_F(Translucency, ASunlitSheetLightsTheWallBehindItTintedAsItsFarSideWouldAndNothingWhenOff) {
    const scene::Scene s = sheet_before_a_wall();
    // Between the sheet and the wall, looking at the wall's shadowed middle.
    scene::Camera camera;
    camera.position = glm::vec3(0.0f, 2.4f, 0.9f * kGap);
    camera.forward = glm::vec3(0.0f, 0.0f, -1.0f);
    camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
    camera.vertical_fov = 0.5f;
    const auto indirect = [&](bool translucency, lpv::Injection injection) {
        samples::Renderer r(context(), s);
        r.settings.width = 48;
        r.settings.height = 32;
        r.settings.lpv.translucency = translucency;
        r.settings.lpv.injection = injection;
        r.render(camera, s.lights[0], {"indirect"});
        return r.layer("indirect");
    };
    // The sheet's far side sends out kTransmission kTint E cos(30 degrees); at its centre, 2 m
    // away, the wall sees a 4 m square of it: view factor 4 x (1 / 2 pi)(2 x (1 / sqrt 2)
    // atan(1 / sqrt 2)) = 0.554.
    const float view_factor = 4.0f * (1.0f / (2.0f * kPi)) * 2.0f * (1.0f / std::sqrt(2.0f)) *
                              std::atan(1.0f / std::sqrt(2.0f));
    const glm::vec3 expected = kWallAlbedo / kPi * kTransmission * kTint * s.lights[0].irradiance *
                               std::cos(kPi / 6) * view_factor;
    const img::Image off = indirect(false, lpv::Injection::Compute);
    double off_red = 0.0;
    for (uint32_t y = 8; y < 24; ++y) {
        for (uint32_t x = 12; x < 36; ++x) off_red += off.at(x, y)[0] / (16.0 * 24.0);
    }
    EXPECT_LT(off_red, 0.05 * expected.r) << "off, the sheet passes nothing";
    for (lpv::Injection injection : lpv::all_injections()) {
        SCOPED_TRACE(lpv::to_string(injection));
        const img::Image on = indirect(true, injection);
        glm::dvec3 added(0.0);
        size_t pixels = 0;
        for (uint32_t y = 8; y < 24; ++y) {
            for (uint32_t x = 12; x < 36; ++x) {
                for (int c = 0; c < 3; ++c) {
                    ASSERT_TRUE(std::isfinite(on.at(x, y)[c]));
                    added[c] += on.at(x, y)[c] - off.at(x, y)[c];
                }
                ++pixels;
            }
        }
        added /= double(pixels);
        std::printf(
            "%s injection: the sheet adds (%.4f, %.4f, %.4f) behind it, %.2f of the view "
            "factor's %.4f in red; red / green %.2f (tint 2)\n",
            lpv::to_string(injection), added.r, added.g, added.b, added.r / expected.r, expected.r,
            added.r / added.g);
        EXPECT_GT(added.r / expected.r, 0.6);
        EXPECT_LT(added.r / expected.r, 1.5);
        EXPECT_NEAR(added.r / added.g, kTint.r / kTint.g, 0.2);
        EXPECT_GT(added.g, added.b);
    }
}

}  // namespace
}  // namespace eng::test
