// The indirect light against the truth kit's Cycles renders (tests/truth/README.md), with the
// engine's defaults: nothing here is chosen per scene. Each test is one row of the goal table
// of the image-quality work; where the method does not reach the goal yet, the test asserts
// what it measures today, says so in its name, and fails if that changes either way, so that an
// improvement updates it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>

#include <glm/gtc/matrix_transform.hpp>
#include "engine/scene/gltf.hpp"
#include "gpu_fixture.hpp"
#include "lpv/cascades.hpp"
#include "samples/renderer.hpp"
#include "truth/kit.hpp"
#include "truth/score.hpp"

namespace eng::test {
namespace {

class Truth : public GpuTest {
protected:
    struct Loaded {
        truth::TruthScene truth;
        scene::Scene scene;
    };

    // A kit scene, loaded once per test binary.
    static const Loaded& kit(const std::string& name) {
        static std::map<std::string, std::unique_ptr<Loaded>> cache;
        auto& slot = cache[name];
        if (!slot) {
            auto t = truth::load_scene(truth::default_kit(), name);
            scene::Scene s = scene::load_gltf(t.gltf);
            slot = std::make_unique<Loaded>(Loaded{std::move(t), std::move(s)});
        }
        return *slot;
    }

    // Our indirect light for a truth scene, the defaults changed by `change`.
    img::Image render(const Loaded& l,
                      const std::function<void(samples::RenderSettings&)>& change = {},
                      const std::function<void(scene::DirectionalLight&)>& sun = {}) {
        samples::Renderer r(context(), l.scene);
        r.settings.width = l.truth.width();
        r.settings.height = l.truth.height();
        if (l.truth.sky) {  // scored against the sky's direct light (truth/kit.hpp)
            r.settings.lpv.sky_light = true;
            r.settings.sky_radiance = *l.truth.sky;
        }
        if (l.truth.glossy) r.settings.lpv.glossy = true;  // metals: scored with reflections
        if (change) change(r.settings);
        scene::DirectionalLight light = l.scene.lights.at(0);
        if (sun) sun(light);
        r.render(l.scene.cameras.at(0), light, {"indirect"});
        return r.layer("indirect");
    }

    truth::Score score(const std::string& name) {
        static std::map<std::string, truth::Score> scores;
        auto it = scores.find(name);
        if (it != scores.end()) return it->second;
        const Loaded& l = kit(name);
        const img::Image ours = render(l);
        truth::write_side_by_side(output_dir() / ("truth_" + name + ".png"), ours, l.truth);
        const truth::Score s = truth::score(ours, l.truth);
        EXPECT_EQ(s.nonfinite, 0u) << name;
        std::printf("%-10s energy %.3f, correlation %.3f, sunlit %.3f, shadowed %.3f\n",
                    name.c_str(), s.energy, s.correlation, s.sunlit.ratio(), s.shadowed.ratio());
        return scores[name] = s;
    }
};

const char* const kScenes[] = {"cornell", "divided", "courtyard", "town", "plaza"};

TEST_F(Truth, TheKitIsThereAndLinesUpWithTheEngine) {
    for (const char* name : kScenes) {
        const Loaded& l = kit(name);
        EXPECT_EQ(l.truth.width(), 320u);
        ASSERT_FALSE(l.scene.cameras.empty()) << name;
        ASSERT_FALSE(l.scene.lights.empty()) << name;
        // Our direct light against the truth's: the camera, the sun and the units line up.
        samples::Renderer r(context(), l.scene);
        r.settings.width = l.truth.width();
        r.settings.height = l.truth.height();
        r.settings.gi = false;
        r.render(l.scene.cameras[0], l.scene.lights[0], {"direct"});
        truth::TruthScene direct = l.truth;
        direct.indirect = l.truth.direct;
        const truth::Score d = truth::score(r.layer("direct"), direct);
        if (std::string(name) == "divided") {
            // The camera stands in the unlit half: no sunlight there, in the truth or ours (a
            // shadow map that leaked would light it).
            EXPECT_EQ(d.all.truth, 0.0);
            EXPECT_EQ(d.all.ours, 0.0);
        } else {
            EXPECT_NEAR(d.energy, 1.0, 0.02) << name;
            EXPECT_GT(d.correlation, 0.97) << name;
        }
    }
}

TEST_F(Truth, IndirectEnergyOfEveryKitSceneIsWithinTheGoal) {
    // Goal: 0.8-1.25 of the truth. Measured: cornell 0.91, divided 0.95, courtyard 0.95,
    // town 1.18, plaza 1.21.
    for (const char* name : kScenes) {
        const truth::Score s = score(name);
        EXPECT_GE(s.energy, 0.8) << name;
        EXPECT_LE(s.energy, 1.25) << name;
    }
}

TEST_F(Truth, TheSkyLightOfTheSkyLitCourtyardIsWithinTheGoal) {
    // The sky light's goal: 0.8-1.25 of the energy of the sky's direct light (Cycles, a uniform
    // sky alone) and a correlation of at least 0.8. Measured: 0.96 and 0.87.
    const truth::Score s = score("courtyard_sky");
    EXPECT_GE(s.energy, 0.8);
    EXPECT_LE(s.energy, 1.25);
    EXPECT_GE(s.correlation, 0.8);
    // The south wall: above the arcade it faces the open sky, behind the walkway it sees the sky
    // only between the pillars (measured 1.16x of its truth).
    const auto& south = s.regions.at("south_wall");
    EXPECT_GT(south.ratio(), 0.8);
    EXPECT_LT(south.ratio(), 1.25);
}

TEST_F(Truth, TheCeilingLampLightsItsRoomAsCyclesDoesButFallsShortOnTheFloorThreeMetresBelow) {
    // Emissive surfaces (lpv/emitters.hpp) against Cycles' direct light from the lamp alone (no
    // sun). Not the goal (0.8-1.25): the room's 3.2 m height makes 0.4 m cells, and the
    // floor 7.5 cells under the lamp gets about half its light even converged (32 propagations:
    // energy 0.66, floor 0.53), as every LPV emitter's far field does
    // (tests/lpv/transport_test.cpp), while the block's top near the lamp is over-lit.
    // Measured: energy 0.60, correlation 0.85, floor 0.48, block 1.17, the red wall 0.48. The
    // bounds hold today's numbers, so that a change either way updates them.
    const truth::Score s = score("lamp");
    EXPECT_GT(s.energy, 0.55);
    EXPECT_LT(s.energy, 0.65);
    EXPECT_GE(s.correlation, 0.8);
    EXPECT_GT(s.regions.at("floor").ratio(), 0.43);
    EXPECT_LT(s.regions.at("floor").ratio(), 0.53);
    EXPECT_GE(s.regions.at("floor").correlation, 0.88);
    EXPECT_GT(s.regions.at("block").ratio(), 1.07);
    EXPECT_LT(s.regions.at("block").ratio(), 1.27);
}

TEST_F(Truth, TheGallerysPolishedFloorReflectsTheWallsAsCyclesDoes) {
    // The glossy reflections' goal: a correlation of at least 0.7 with Cycles' glossy light
    // inside the reflection (the gallery's metal floor, which reflects only). Measured: 0.83,
    // and 1.15 of its energy (half-resolution resolve, the default; 0.74 and 1.02 before the RSM
    // was merged from 256^2).
    const truth::Score s = score("gallery");
    const auto& floor = s.regions.at("floor");
    EXPECT_GE(floor.correlation, 0.7);
    EXPECT_GT(floor.ratio(), 0.8);
    EXPECT_LT(floor.ratio(), 1.25);
    // Without them the metal floor gets no indirect light at all.
    const truth::Score off = truth::score(
        render(kit("gallery"), [](samples::RenderSettings& r) { r.lpv.glossy = false; }),
        kit("gallery").truth);
    EXPECT_EQ(off.regions.at("floor").ours, 0.0);
}

TEST_F(Truth, TheSecondBounceCarriesTheEnergyCyclesGivesIt) {
    // --bounces 2 against Cycles with exactly two diffuse bounces (indirect2.exr): the second
    // bounce alone, ours (two bounces less one) against the truth's (indirect2 - indirect), in
    // luminance over the surface pixels. Goal 0.7-1.4 on the Cornell box and the courtyard;
    // measured 1.21 and 0.88 (Cycles' second bounce is 0.29 and 0.35 of its first there).
    for (const char* name : {"courtyard", "cornell"}) {
        const Loaded& l = kit(name);
        ASSERT_FALSE(l.truth.indirect2.pixels.empty()) << name << ": no indirect2.exr";
        const img::Image one = render(l);
        const img::Image two = render(l, [](samples::RenderSettings& r) { r.lpv.bounces = 2; });
        double ours = 0.0, truth = 0.0, first = 0.0;
        for (size_t i = 0; i < size_t(l.truth.width()) * l.truth.height(); ++i) {
            if (l.truth.index.pixels[i * 4] < 0.5f) continue;  // no surface
            const double a =
                truth::luminance(&two.pixels[i * 4]) - truth::luminance(&one.pixels[i * 4]);
            ASSERT_TRUE(std::isfinite(a));
            ours += a;
            truth += truth::luminance(&l.truth.indirect2.pixels[i * 4]) -
                     truth::luminance(&l.truth.indirect.pixels[i * 4]);
            first += truth::luminance(&l.truth.indirect.pixels[i * 4]);
        }
        std::printf("%s: second bounce %.3f of Cycles' (which is %.2f of its first)\n", name,
                    ours / truth, truth / first);
        EXPECT_GT(ours / truth, 0.7) << name;
        EXPECT_LT(ours / truth, 1.4) << name;
    }
}

TEST_F(Truth, TheSharedCornellBoxIsWithinTheEnergyCorrelationAndSunlitGoalsToo) {
    const auto folder = shared_scene("blender-cornell-sun");  // fails where CI is set
    if (folder.empty()) GTEST_SKIP() << "../shared/scenes/blender-cornell-sun is not present";
    const truth::TruthScene t = truth::load_shared_scene(folder);
    const scene::Scene s = scene::load_gltf(t.gltf);
    const Loaded l{t, s};
    const truth::Score sc = truth::score(render(l), t);
    std::printf("shared cornell: energy %.3f, correlation %.3f, sunlit %.3f, shadowed %.3f\n",
                sc.energy, sc.correlation, sc.sunlit.ratio(), sc.shadowed.ratio());
    EXPECT_GE(sc.energy, 0.8);  // measured 0.94
    EXPECT_LE(sc.energy, 1.25);
    EXPECT_GE(sc.correlation, 0.8);  // measured 0.89
    // Its sunlit floor patch beside the sunlit side of the tall block: 0.83 with the floors'
    // volumes (Settings::floor_volumes), 0.67 without, where the block's light was masked off
    // the floor with the floor's own.
    EXPECT_GE(sc.sunlit.ratio(), 0.75);
    EXPECT_LE(sc.sunlit.ratio(), 1.33);
    EXPECT_GE(sc.shadowed.ratio(), 0.75);  // measured 0.96
    EXPECT_LE(sc.shadowed.ratio(), 1.33);
}

TEST_F(Truth, PerPixelCorrelationMeetsTheGoal) {
    // Goal: Cornell >= 0.85, courtyard >= 0.8, divided room >= 0.6. Measured 0.86, 0.94, 0.88;
    // the town 0.95 and the plaza 0.93.
    EXPECT_GE(score("cornell").correlation, 0.85);
    EXPECT_GE(score("courtyard").correlation, 0.8);
    EXPECT_GE(score("divided").correlation, 0.6);
    EXPECT_GE(score("town").correlation, 0.8);
    EXPECT_GE(score("plaza").correlation, 0.8);
}

TEST_F(Truth, SunlitAndShadowedRatiosAreWithinTheGoalOutdoorsButSunlitFloorsFallShort) {
    // Goal: ours / truth within 0.75-1.33 on sunlit and on shadowed pixels, each. It holds for
    // the courtyard (measured 1.06 and 0.89) and the town (1.13, 1.17), the shared Cornell box
    // (TheSharedCornellBox...), and on the shadowed pixels everywhere. Short: the Cornell box's
    // sunlit floor (0.20), whose truth is the light of sunlit slivers of the blocks that no RSM
    // resolves, and the plaza's (0.61), lit by walls farther away than 16 steps carry light
    // (tests/truth/README.md, "What holds the sunlit row back").
    for (const char* name : {"courtyard", "town"}) {
        const truth::Score s = score(name);
        EXPECT_GE(s.sunlit.ratio(), 0.75) << name;
        EXPECT_LE(s.sunlit.ratio(), 1.33) << name;
    }
    for (const char* name : {"cornell", "courtyard", "town", "plaza", "divided"}) {
        const truth::Score s = score(name);
        EXPECT_GE(s.shadowed.ratio(), 0.75) << name;
        EXPECT_LE(s.shadowed.ratio(), 1.33) << name;
    }
    EXPECT_NEAR(score("cornell").sunlit.ratio(), 0.20, 0.1);
    EXPECT_NEAR(score("plaza").sunlit.ratio(), 0.61, 0.15);
}

TEST_F(Truth, TheThinDividersDarkFaceStaysDark) {
    // Goal: the divider's dark face (truth: 0) under 5 % of the lit half's mean. Measured 0.99 %.
    const truth::Score s = score("divided");
    const double ratio = s.regions.at("divider_dark").ours / s.regions.at("lit_half").ours;
    std::printf("divider's dark face: %.4f of the lit half\n", ratio);
    EXPECT_LT(ratio, 0.05);
    // The dark half as a whole gets about its truth, from what comes through the doorway.
    EXPECT_GT(s.regions.at("dark_half").ratio(), 0.3);
    EXPECT_LT(s.regions.at("dark_half").ratio(), 1.5);
}

TEST_F(Truth, TheThinDividerHoldsAtEveryCellSizeNearTheDefault) {
    // Where the walls fall on the grid moves the light by up to 30 % (lpv/cascades.hpp), but
    // light must not come through the roof or the divider at any cell size: with cells of
    // 0.8-1.25x the default, the divided room's correlation stays high and the divider's dark
    // face dark (measured: correlation 0.87-0.93, the dark face at most 2.3 % of the lit half,
    // energy 0.50-1.43). Before the resolve left out the cells beyond the GV's blockers, five of
    // these ten sizes had the sunlit roof's light on the top of the dark half's walls
    // (correlation 0.18-0.73, energy up to 2.6x).
    const Loaded& l = kit("divided");
    const float cell = lpv::auto_cell_size(l.scene.bounds(), lpv::robust_bounds(l.scene));
    for (const float f : truth::kCellSweep) {
        const truth::Score s = truth::score(
            render(l, [&](samples::RenderSettings& r) { r.lpv.cell_size = f * cell; }), l.truth);
        const double dark = s.regions.at("divider_dark").ours / s.regions.at("lit_half").ours;
        std::printf("cells of %.3f m: energy %.3f, correlation %.3f, divider's dark face %.4f\n",
                    f * cell, s.energy, s.correlation, dark);
        EXPECT_GE(s.correlation, 0.8) << f;
        EXPECT_LT(dark, 0.05) << f;
    }
}

}  // namespace
}  // namespace eng::test

namespace eng::test {
namespace {

double mean_luminance(const img::Image& im) {
    double sum = 0;
    for (size_t i = 0; i < im.pixels.size() / 4; ++i) sum += truth::luminance(&im.pixels[i * 4]);
    return sum / double(im.pixels.size() / 4);
}

TEST_F(Truth, TheIndirectLightDoesNotDependOnTheRsmSize) {
    // Goal: the energy over RSM 32^2 - 512^2 within +-5 % (flux per texel is albedo x irradiance
    // x texel area, so the injected flux does not depend on it; what moves is where the texels
    // fall, which the RSM rendered at 256^2 or more and merged into the VPLs keeps fine:
    // Settings::rsm_supersample). Measured: cornell +-1.8 %, courtyard +-0.6 % (+-4.9 % and
    // +-3.9 % before the merge, by the phase a mis-snapped texel grid gave these five sizes;
    // tests/truth/README.md).
    for (const char* name : {"cornell", "courtyard"}) {
        double lo = 1e30, hi = 0;
        for (uint32_t rsm : {32u, 64u, 128u, 256u, 512u}) {
            const double e =
                mean_luminance(render(kit(name), [&](auto& s) { s.lpv.rsm_size = rsm; }));
            // std::min and std::max would drop a NaN; a black frame would spread by nothing.
            ASSERT_TRUE(std::isfinite(e) && e > 0.0) << name << " at RSM " << rsm << ": " << e;
            lo = std::min(lo, e);
            hi = std::max(hi, e);
        }
        const double spread = (hi - lo) / (hi + lo);
        std::printf("%s: indirect over RSM 32^2-512^2 within +-%.1f %%\n", name, 100 * spread);
        EXPECT_LT(spread, 0.05) << name;
    }
}

TEST_F(Truth, TurningTheSunByHalfADegreeChangesTheIndirectLightByUnderTwoPercent) {
    // Goal: < 2 % per 0.5 degree step, over 14 steps (7 degrees). Cycles' own means for the
    // Cornell box (sun_turns.json) move by 0.2-0.5 % a step; ours must follow them, its ratio to
    // them within 5 % over all the turns. What once moved ours: where the rendered RSM texels
    // fall on the sunlit patch's edges (a dozen texels across when the RSM covered the finest
    // cascade, 4x the box: 2.6 % steps; now fitted to the scene, cascades.hpp), and a block's
    // side that the sun grazes, one texel of full flux or none, whose light the emitter mask
    // then let onto the floor (a 20 % step; now faded, lpv_math.h rsm_grazing_weight).
    // Measured: cornell 1.4 % at most, its ratio 0.89-0.93; courtyard 1.0 % (tests/truth/
    // README.md).
    for (const char* name : {"cornell", "courtyard"}) {
        const Loaded& l = kit(name);
        double previous = 0, worst = 0, lo = 1e30, hi = 0;
        size_t matched = 0;  // turns with a Cycles mean
        for (int k = 0; k < 15; ++k) {
            const float turn = 0.5f * float(k);
            const double e = mean_luminance(render(l, {}, [&](scene::DirectionalLight& sun) {
                const glm::mat3 rotation(
                    glm::rotate(glm::mat4(1.0f), glm::radians(turn), glm::vec3(0, 1, 0)));
                sun.direction = glm::normalize(rotation * sun.direction);
            }));
            // A NaN (or a black frame's 0 / 0) would be dropped by std::max.
            ASSERT_TRUE(std::isfinite(e) && e > 0.0) << name << " step " << k << ": " << e;
            if (k > 0) worst = std::max(worst, std::abs(e / previous - 1.0));
            previous = e;
            const auto& truth = l.truth.sun_turns;
            const auto at = std::find_if(truth.begin(), truth.end(), [&](const truth::SunTurn& t) {
                return t.degrees == turn;
            });
            if (at == truth.end()) continue;
            ++matched;
            lo = std::min(lo, e / at->indirect_mean);
            hi = std::max(hi, e / at->indirect_mean);
        }
        std::printf("%s: the largest change per 0.5 degree of sun: %.2f %%\n", name, 100 * worst);
        EXPECT_LT(worst, 0.02) << name;
        if (std::string(name) == "cornell") {
            ASSERT_EQ(matched, 15u) << "tests/truth/cornell/sun_turns.json: turns 0, 0.5, ..., 7";
            std::printf("cornell: ours / Cycles over the turns %.3f-%.3f\n", lo, hi);
            EXPECT_LT(hi / lo, 1.05);
        }
    }
}

TEST_F(Truth, CoarserCascadesServeFartherBandsAndDistantBuildingsGetBounceLight) {
    // Goal, for a scene of 300 m or more: each cascade serves its distance band, and distant
    // buildings get bounce light. The town is 800 m across with towers 150-350 m from the
    // camera: the street is resolved from the finest cascade, the towers from coarser ones,
    // each band farther than the last, and the towers get about their truth (measured 1.06x;
    // with one cascade they get nothing). With its 4.2 m cells (from its street's buildings,
    // not its towers: lpv/cascades.hpp) the finest cascade serves the street (measured: 62320
    // pixels, 22 m away on average), the second the street's far end (2139, 88 m), the third
    // the towers (1605, 215 m) and the fourth the farthest towers' tops (29, 276 m).
    const Loaded& town = kit("town");
    samples::Renderer r(context(), town.scene);
    r.settings.width = town.truth.width();
    r.settings.height = town.truth.height();
    r.render(town.scene.cameras[0], town.scene.lights[0], {"indirect", "depth"});
    const img::Image depth = r.layer("depth");
    const auto cascades = r.lpv().cascades();
    const auto m =
        scene::camera_matrices(town.scene.cameras[0], float(depth.width) / float(depth.height));
    std::vector<size_t> pixels(cascades.size() + 1, 0);
    std::vector<double> distance(cascades.size() + 1, 0.0);
    for (uint32_t y = 0; y < depth.height; ++y) {
        for (uint32_t x = 0; x < depth.width; ++x) {
            const float d = depth.at(x, y)[0];
            if (d >= 1.0f) continue;
            const glm::vec3 p = pixel_position(m.inv_view_proj, x, y, depth.width, depth.height, d);
            size_t c = 0;
            // The resolve's rule (resolve.comp): the finest cascade with a cell of margin.
            for (; c < cascades.size(); ++c) {
                const glm::vec3 q = (p - cascades[c].origin) / cascades[c].cell_size;
                const glm::vec3 to_border = glm::min(q, glm::vec3(float(cascades[c].n)) - q);
                if (std::min({to_border.x, to_border.y, to_border.z}) >= 1.0f) break;
            }
            ++pixels[c];
            distance[c] += glm::length(p - m.position);
        }
    }
    for (size_t c = 0; c < cascades.size(); ++c) {
        std::printf("cascade %zu (cells of %.1f m): %zu pixels, mean distance %.0f m\n", c,
                    cascades[c].cell_size, pixels[c], pixels[c] ? distance[c] / pixels[c] : 0.0);
        if (c > 0 && pixels[c] > 0 && pixels[c - 1] > 0) {
            EXPECT_GT(distance[c] / pixels[c], distance[c - 1] / pixels[c - 1]) << c;
        }
    }
    EXPECT_EQ(pixels[cascades.size()], 0u) << "pixels outside every cascade";
    EXPECT_GT(pixels[0], 10000u);
    EXPECT_GT(pixels[1], 500u);
    EXPECT_GT(pixels[2], 500u);
    EXPECT_GT(distance[2] / pixels[2], 150.0);  // the towers
    const truth::Score s = truth::score(r.layer("indirect"), town.truth);
    const double towers = s.regions.at("towers").ratio();
    const truth::Score one = truth::score(
        render(town, [](samples::RenderSettings& rs) { rs.lpv.cascades = 1; }), town.truth);
    std::printf("towers: %.2f of their truth; with one cascade %.2f\n", towers,
                one.regions.at("towers").ratio());
    EXPECT_GT(towers, 0.7);
    EXPECT_LT(towers, 1.5);
    EXPECT_LT(one.regions.at("towers").ratio(), 0.5 * towers);
}

TEST_F(Truth, APhysicalSunOnTenKilometresStaysFiniteAndLinear) {
    // Goal: a 1000 W/m^2 sun on a 10 km scene (the plaza's ground) gives no inf or NaN in the
    // default f16 volumes, and the indirect light is linear in the sun to 1 %: the volumes hold
    // intensity per unit area, whatever the cells' size, relative to the sun's irradiance
    // (LpvModule::volume_scale), whatever the sun. Up to the largest sun a light may have
    // (scene::kMaxIrradiance, 1e5 W/m^2): before the volumes were relative to the sun, f16 clipped
    // there and the indirect light came out at 0.25 of linear. Measured: 100.0x for 100x the
    // sun, and 1e4 to 0.1 % for 1e4x.
    const Loaded& plaza = kit("plaza");
    const float suns[3] = {1000.0f, 10.0f, scene::kMaxIrradiance};
    double means[3] = {0, 0, 0};
    for (int i = 0; i < 3; ++i) {
        const img::Image im =
            render(plaza, {}, [&](scene::DirectionalLight& l) { l.irradiance = suns[i]; });
        size_t bad = 0;
        for (float v : im.pixels) bad += !std::isfinite(v);
        EXPECT_EQ(bad, 0u) << suns[i] << " W/m^2";
        means[i] = mean_luminance(im);
    }
    std::printf("plaza: indirect at 1000 W/m^2 is %.4f x that at 10 W/m^2, at 1e5 %.1f x\n",
                means[0] / means[1], means[2] / means[1]);
    EXPECT_NEAR(means[0] / means[1], 100.0, 1.0);
    EXPECT_NEAR(means[2] / means[1], 1.0e4, 100.0);
    EXPECT_GT(means[1], 0.0);
}

}  // namespace
}  // namespace eng::test
