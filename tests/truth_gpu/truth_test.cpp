// The indirect light against the truth kit's Cycles renders (tests/truth/README.md), with the
// engine's defaults: nothing here is chosen per scene. Each test is one row of the goal table
// of the image-quality work; where the method does not reach the goal yet, the test asserts
// what it measures today, says so in its name, and fails if that changes either way, so that an
// improvement updates it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>

#include "engine/scene/gltf.hpp"
#include "gpu_fixture.hpp"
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
            EXPECT_EQ(d.all.truth, 0.0);  // the camera stands in the unlit half
        } else {
            EXPECT_NEAR(d.energy, 1.0, 0.02) << name;
            EXPECT_GT(d.correlation, 0.97) << name;
        }
    }
}

TEST_F(Truth, IndirectEnergyOfEveryKitSceneIsWithinTheGoal) {
    // Goal: 0.8-1.25 of the truth. Measured: cornell 0.84, divided 0.85, courtyard 0.97,
    // town 1.22, plaza 1.06.
    for (const char* name : kScenes) {
        const truth::Score s = score(name);
        EXPECT_GE(s.energy, 0.8) << name;
        EXPECT_LE(s.energy, 1.25) << name;
    }
}

TEST_F(Truth, TheSharedCornellBoxIsWithinTheEnergyGoalToo) {
    const auto folder = shared_scene("blender-cornell-sun");
    if (folder.empty()) {
        if (std::getenv("CI")) FAIL() << "../shared/scenes/blender-cornell-sun is missing in CI";
        GTEST_SKIP() << "../shared/scenes/blender-cornell-sun is not present";
    }
    const truth::TruthScene t = truth::load_shared_scene(folder);
    const scene::Scene s = scene::load_gltf(t.gltf);
    const Loaded l{t, s};
    const truth::Score sc = truth::score(render(l), t);
    std::printf("shared cornell: energy %.3f, correlation %.3f\n", sc.energy, sc.correlation);
    EXPECT_GE(sc.energy, 0.8);  // measured 0.94
    EXPECT_LE(sc.energy, 1.25);
    EXPECT_GE(sc.correlation, 0.8);  // measured 0.83
}

TEST_F(Truth, PerPixelCorrelationMeetsTheGoal) {
    // Goal: Cornell >= 0.85, courtyard >= 0.8, divided room >= 0.6. Measured 0.90, 0.93, 0.90;
    // the town 0.92 and the plaza 0.93.
    EXPECT_GE(score("cornell").correlation, 0.85);
    EXPECT_GE(score("courtyard").correlation, 0.8);
    EXPECT_GE(score("divided").correlation, 0.6);
    EXPECT_GE(score("town").correlation, 0.8);
    EXPECT_GE(score("plaza").correlation, 0.8);
}

TEST_F(Truth, SunlitAndShadowedRatiosAreWithinTheGoalOutdoorsButSunlitFloorsFallShort) {
    // Goal: ours / truth within 0.75-1.33 on sunlit and on shadowed pixels, each. It holds for
    // the courtyard (measured 0.99 and 0.94) and the town (1.23, 1.22), and on the shadowed
    // pixels everywhere. Sunlit pixels that are floors facing the sky, whose truth comes from
    // the few sunlit walls beside them, get less: their cells' light comes mostly from
    // themselves, and the emitter mask that keeps a floor from lighting itself also dims the
    // walls' light there (measured: the Cornell box's sunlit floor 0.20, the plaza's 0.52).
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
    EXPECT_NEAR(score("plaza").sunlit.ratio(), 0.52, 0.15);
}

TEST_F(Truth, TheThinDividersDarkFaceStaysDark) {
    // Goal: the divider's dark face (truth: 0) under 5 % of the lit half's mean. Measured 1.4 %.
    const truth::Score s = score("divided");
    const double ratio = s.regions.at("divider_dark").ours / s.regions.at("lit_half").ours;
    std::printf("divider's dark face: %.4f of the lit half\n", ratio);
    EXPECT_LT(ratio, 0.05);
    // The dark half as a whole gets about its truth, from what comes through the doorway.
    EXPECT_GT(s.regions.at("dark_half").ratio(), 0.3);
    EXPECT_LT(s.regions.at("dark_half").ratio(), 1.5);
}

}  // namespace
}  // namespace eng::test
