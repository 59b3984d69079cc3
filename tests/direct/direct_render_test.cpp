// Direct lighting on the device against the CPU reference tracer and the Cycles truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/image/image_files.hpp"
#include "engine/scene/builtin.hpp"
#include "engine/scene/gltf.hpp"
#include "gpu_fixture.hpp"
#include "image_compare.hpp"
#include "reference_tracer.hpp"
#include "samples/renderer.hpp"

namespace eng::test {
namespace {

class DirectRender : public GpuTest {};

img::Image render_direct(vk::Context& context, const scene::Scene& s, uint32_t w, uint32_t h) {
    samples::Renderer renderer(context, s);
    renderer.settings.width = w;
    renderer.settings.height = h;
    renderer.render(s.cameras.at(0), s.lights.at(0), {"direct"});
    return renderer.layer("direct");
}

TEST_F(DirectRender, CornellBoxMatchesTheStoredExpectedImage) {
    const scene::Scene cornell = scene::cornell_box();
    const img::Image actual = render_direct(context(), cornell, 160, 120);
    img::write_exr(output_dir() / "cornell_direct.exr", actual);
    img::write_png(output_dir() / "cornell_direct.png", actual);
    const img::Image expected =
        img::read_exr(std::filesystem::path(TEST_DATA_DIR) / "cornell_direct_160x120.exr");
    // Rasterization and the tracer sample the same pixel centres; what differs is the shadow
    // map's filtered edge (about one texel) and 16-bit float storage.
    EXPECT_TRUE(images_match(actual, expected, 0.03f, 0.02, "cornell_direct"));
    const img::Mean a = img::mean(actual), e = img::mean(expected);
    EXPECT_NEAR(a.r, e.r, 0.02 * e.r);
    EXPECT_NEAR(a.g, e.g, 0.02 * e.g);
}

TEST_F(DirectRender, APointInShadowIsDarkAndALitOneIsNot) {
    const scene::Scene cornell = scene::cornell_box();
    const uint32_t w = 320, h = 240;
    const img::Image actual = render_direct(context(), cornell, w, h);
    // The tracer tells which floor pixels the sun reaches; take one deep inside the lit patch
    // and one deep inside the shadow (all neighbours within 3 pixels agree).
    ReferenceTracer tracer(cornell);
    const auto m = scene::camera_matrices(cornell.cameras[0], float(w) / float(h));
    const glm::vec3 to_sun = -glm::normalize(cornell.lights[0].direction);
    std::vector<int> state(w * h, -1);  // 1 lit floor, 0 shadowed floor, -1 other
    for (uint32_t y = 0; y < h; ++y) {
        for (uint32_t x = 0; x < w; ++x) {
            glm::vec3 o, d;
            tracer.pixel_ray(m, x, y, w, h, o, d);
            const TraceHit hit = tracer.trace(o, d);
            if (!hit.hit || hit.normal.y < 0.99f || hit.position.y > 0.01f) continue;
            state[y * w + x] = tracer.visible_to_sun(hit.position, hit.normal, to_sun) ? 1 : 0;
        }
    }
    auto deep = [&](int wanted, uint32_t& px, uint32_t& py) {
        for (uint32_t y = 3; y + 3 < h; ++y) {
            for (uint32_t x = 3; x + 3 < w; ++x) {
                bool all = true;
                for (int dy = -3; dy <= 3 && all; ++dy) {
                    for (int dx = -3; dx <= 3 && all; ++dx)
                        all = state[(y + dy) * w + (x + dx)] == wanted;
                }
                if (all) {
                    px = x;
                    py = y;
                    return true;
                }
            }
        }
        return false;
    };
    uint32_t lx = 0, ly = 0, sx = 0, sy = 0;
    ASSERT_TRUE(deep(1, lx, ly)) << "no sunlit floor patch in view";
    ASSERT_TRUE(deep(0, sx, sy)) << "no shadowed floor in view";
    const float lit = actual.at(lx, ly)[0];
    const float dark = actual.at(sx, sy)[0];
    // Lit white floor: 0.725 / pi * pi * cos(20 deg) = 0.68.
    EXPECT_NEAR(lit, 0.725f * to_sun.y, 0.02f) << "lit pixel " << lx << "," << ly;
    EXPECT_LT(dark, 1e-3f) << "shadowed pixel " << sx << "," << sy;
}

TEST_F(DirectRender, TheBlenderCornellBoxMatchesCyclesDirectLight) {
    const auto gltf = shared_scene("blender-cornell-sun/cornell.gltf");
    const auto truth_path = shared_scene("blender-cornell-sun/truth/direct.exr");
    if (gltf.empty() || truth_path.empty()) {
        GTEST_SKIP() << "../shared/scenes/blender-cornell-sun is not present";
    }
    const scene::Scene s = scene::load_gltf(gltf);
    const img::Image truth = img::read_exr(truth_path);
    const img::Image actual = render_direct(context(), s, truth.width, truth.height);
    img::write_exr(output_dir() / "blender_cornell_direct.exr", actual);
    img::write_png(output_dir() / "blender_cornell_direct.png", actual);
    const img::Mean a = img::mean(actual), t = img::mean(truth);
    // Same units (radiance 1 for white facing the sun): the means agree to a few percent; the
    // rest is Cycles' noise and the shadow map's edges.
    EXPECT_NEAR(a.r / t.r, 1.0, 0.05);
    EXPECT_NEAR(a.g / t.g, 1.0, 0.05);
    EXPECT_NEAR(a.b / t.b, 1.0, 0.05);
    EXPECT_TRUE(images_match(actual, truth, 0.05f, 0.03, "blender_cornell_direct"));
}

TEST_F(DirectRender, AnEmissiveMaterialAddsItsRadianceWhereverItIsSeen) {
    // The Cornell box's red wall made to emit: its pixels gain exactly the emitted radiance
    // (glTF emissiveFactor, W/(m^2 sr), times its emissive texture), every other pixel stays as
    // it was. Once with the factor alone, once with a linear 1 x 1 texture of (0.5, 1, 0).
    const scene::Scene plain = scene::cornell_box();
    const uint32_t w = 160, h = 120;
    const img::Image before = render_direct(context(), plain, w, h);
    for (const bool textured : {false, true}) {
        SCOPED_TRACE(textured ? "textured" : "factor");
        scene::Scene glowing = plain;
        const auto red =
            std::find_if(glowing.materials.begin(), glowing.materials.end(),
                         [](const scene::Material& m) { return m.name == "cornell_red"; });
        ASSERT_NE(red, glowing.materials.end());
        red->emissive = glm::vec3(2.0f, 0.5f, 0.25f);
        glm::vec3 emission = red->emissive;
        if (textured) {
            glowing.textures.push_back({"glow", 1, 1, {128, 255, 0, 255}, false});
            red->emissive_texture = int32_t(glowing.textures.size() - 1);
            emission *= glm::vec3(128.0f / 255.0f, 1.0f, 0.0f);
        }
        const img::Image after = render_direct(context(), glowing, w, h);
        size_t emitting = 0, unchanged = 0, other = 0;
        for (uint32_t y = 0; y < h; ++y) {
            for (uint32_t x = 0; x < w; ++x) {
                const glm::vec3 d =
                    glm::vec3(after.at(x, y)[0], after.at(x, y)[1], after.at(x, y)[2]) -
                    glm::vec3(before.at(x, y)[0], before.at(x, y)[1], before.at(x, y)[2]);
                // Both layers are half floats: a sum near 2 is stored to about 1e-3.
                if (glm::all(glm::lessThan(glm::abs(d - emission), glm::vec3(4e-3f)))) {
                    ++emitting;
                } else if (glm::all(glm::equal(d, glm::vec3(0.0f)))) {
                    ++unchanged;
                } else {
                    ++other;  // NaN lands here too
                }
            }
        }
        std::printf("emissive wall: %zu pixels gained its radiance, %zu unchanged, %zu other\n",
                    emitting, unchanged, other);
        EXPECT_GT(emitting, size_t(w * h / 20)) << "the red wall fills a tenth of the view";
        EXPECT_GT(unchanged, size_t(w * h / 2));
        EXPECT_EQ(other, 0u);
    }
}

}  // namespace
}  // namespace eng::test
