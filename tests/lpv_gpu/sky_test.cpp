// The sky light (Settings::sky_light): its volume against the sky's exact irradiance in a scene
// built here, its cost when off, reuse with it, and its errors. The fog (Settings::fog) against
// the analytic attenuation and in-scattering of a sunlit medium over open ground.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "direct/direct_lighting.hpp"
#include "engine/graph/executor.hpp"
#include "engine/graph/readback.hpp"
#include "engine/scene/builtin.hpp"
#include "engine/scene/gpu_scene.hpp"
#include "gpu_fixture.hpp"
#include "lpv/lpv_math.hpp"
#include "lpv/lpv_module.hpp"
#include "lpv_gpu_util.hpp"
#include "samples/renderer.hpp"

namespace eng::test {
namespace {

constexpr float kPi = 3.14159265f;

// An 80 m x 80 m ground at y = 0 (so that no low direction passes under its edge from below it)
// and a 4 m x 4 m roof 2 m above its centre, open on every side.
scene::Scene carport(bool roof = true) {
    scene::Scene s;
    s.name = "carport";
    s.materials.push_back({"grey", glm::vec4(0.5f, 0.5f, 0.5f, 1.0f)});
    const auto quad = [&](float half, float y) {
        const uint32_t base = uint32_t(s.vertices.size());
        for (glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)})
            s.vertices.push_back({glm::vec3(c.x * half, y, c.y * half), glm::vec3(0, 1, 0)});
        const uint32_t first = uint32_t(s.indices.size());
        for (uint32_t i : {0u, 2u, 1u, 0u, 3u, 2u}) s.indices.push_back(base + i);
        s.draws.push_back({first, 6, 0, uint32_t(s.meshes.size())});
        s.meshes.push_back({"quad", 1});
    };
    quad(40.0f, 0.0f);
    if (roof) quad(2.0f, 2.0f);
    s.lights.push_back({});
    s.node_count = uint32_t(s.meshes.size()) + 1;
    return s;
}

class Sky : public GpuTest {
protected:
    // The sky volume of one 16^3 cascade of 1 m cells over the carport, cell (x, y, z) at
    // world (x - 8 + 0.5, y - 1 + 0.5, z - 8 + 0.5).
    std::vector<glm::vec4> sky_volume() {
        const scene::Scene s = carport();
        scene::GpuScene gpu(context(), s);
        mod::Registry registry(&context());
        auto& gi = registry.add<lpv::LpvModule>(context());
        gi.settings.cascades = 1;
        gi.settings.grid = 16;
        gi.settings.format = lpv::VolumeFormat::Float32;
        gi.settings.sky_light = true;
        lpv::FrameInputs in;
        in.scene = &gpu;
        in.sun = s.lights[0];
        in.sky_radiance = glm::vec3(1.0f);
        in.resolution = {64, 64};
        lpv::CascadeGrid g;
        g.origin = glm::vec3(-8.0f, -1.0f, -8.0f);
        g.cell_size = 1.0f;
        g.n = 16;
        in.cascades = {g};
        gi.set_frame(in);
        rg::RenderGraph graph;
        registry.build(graph, "gi.sky", "on");
        const rg::ImageHandle h = graph.blackboard().image(gi.names().sky);
        rg::ImageReadback rb(context(), graph.resource(h.index).image, "sky");
        rb.add_to(graph, h);
        rg::GraphExecutor executor(context(), pipelines());
        executor.run(graph.compile());
        executor.wait_idle();
        std::vector<glm::vec4> v(rb.size() / sizeof(glm::vec4));
        std::memcpy(v.data(), rb.data(), rb.size());
        return v;
    }
};

// Irradiance per unit of sky radiance at normal n from a cell's sky SH.
float irradiance(const glm::vec4& c, glm::vec3 n) {
    return lpv::shared::irradiance(c, n);
}

TEST_F(Sky, TheSkyVolumeGivesTheSkysIrradianceOpenUnderARoofAndBelowTheGround) {
    const std::vector<glm::vec4> v = sky_volume();
    ASSERT_EQ(v.size(), 16u * 16u * 16u);
    const auto cell = [&](int x, int y, int z) { return v[size_t(x + 16 * (y + 16 * z))]; };
    const glm::vec3 up(0, 1, 0), side(1, 0, 0), down(0, -1, 0);
    // Half a metre above the ground at a corner, 8 m from the roof: the open sky, pi on a floor,
    // pi / 2 on a wall, nothing on a ceiling (the 2-band SH of a hemisphere is exact for these).
    const glm::vec4 open = cell(15, 1, 15);
    const glm::vec4 above_roof = cell(8, 3, 8);
    const glm::vec4 under_roof = cell(8, 1, 8);
    const glm::vec4 below_ground = cell(4, 0, 4);
    std::printf(
        "open: %.3f pi up, %.3f pi side, %.3f pi down; above the roof %.3f pi; under it "
        "%.3f pi; below the ground %.3f pi\n",
        irradiance(open, up) / kPi, irradiance(open, side) / kPi, irradiance(open, down) / kPi,
        irradiance(above_roof, up) / kPi, irradiance(under_roof, up) / kPi,
        irradiance(below_ground, up) / kPi);
    // The roof, 1.5 m up and 7-11 m away, hides a few of the lowest directions.
    EXPECT_NEAR(irradiance(open, up), kPi, 0.05 * kPi);
    EXPECT_NEAR(irradiance(open, side), 0.5 * kPi, 0.05 * kPi);
    EXPECT_NEAR(irradiance(open, down), 0.0, 0.03 * kPi);
    EXPECT_NEAR(irradiance(above_roof, up), kPi, 0.01 * kPi);
    // 1.5 m under a 4 m roof, 0.5 m off its centre: about 0.4 of the sky's irradiance is left
    // (a centred disc of radius 2 leaves 1 - 4 / 6.25 = 0.36). Measured 0.48: 32 directions, and
    // the views' texels (0.87 of a cell, here 0.87 m) move the roof's edges by up to half of one.
    EXPECT_GT(irradiance(under_roof, up), 0.3 * kPi);
    EXPECT_LT(irradiance(under_roof, up), 0.55 * kPi);
    // The ground hides the whole sky from below it.
    EXPECT_EQ(below_ground, glm::vec4(0.0f));
}

// Renders the atrium at a small size with the sky light on or off; the node names and the
// indirect layer.
struct Frame {
    std::vector<std::string> nodes;
    img::Image indirect;
};
Frame atrium_frame(vk::Context& context, const scene::Scene& atrium, bool sky,
                   std::optional<glm::vec3> radiance = {}) {
    samples::Renderer r(context, atrium);
    r.settings.width = 96;
    r.settings.height = 64;
    r.settings.lpv.sky_light = sky;
    r.settings.sky_radiance = radiance;
    r.render(atrium.cameras.at(0), atrium.lights.at(0), {"indirect"});
    Frame f{{}, r.layer("indirect")};
    for (const auto& t : r.timings()) f.nodes.push_back(t.name);
    return f;
}

double mean_rgb(const img::Image& a) {
    double sum = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        if (i % 4 != 3) sum += a.pixels[i];
    }
    return sum / double(a.pixels.size());
}

TEST_F(Sky, OffItBuildsNothingAndOnItAddsLightInProportionToTheSky) {
    const scene::Scene atrium = scene::atrium();
    const Frame off = atrium_frame(context(), atrium, false);
    for (const std::string& n : off.nodes) EXPECT_FALSE(n.starts_with("lpv.sky")) << n;
    const glm::vec3 sky(0.2f, 0.3f, 0.5f);
    const Frame on = atrium_frame(context(), atrium, true, sky);
    EXPECT_NE(std::find(on.nodes.begin(), on.nodes.end(), "lpv.sky"), on.nodes.end());
    EXPECT_NE(std::find(on.nodes.begin(), on.nodes.end(), "lpv.sky.depth"), on.nodes.end());
    const Frame twice = atrium_frame(context(), atrium, true, 2.0f * sky);
    // What the sky adds, per channel: linear in its radiance, and bluer for a bluer sky.
    double added[3] = {0, 0, 0}, added_twice[3] = {0, 0, 0};
    for (size_t i = 0; i < off.indirect.pixels.size(); ++i) {
        if (i % 4 == 3) continue;
        ASSERT_TRUE(std::isfinite(on.indirect.pixels[i]));
        added[i % 4] += on.indirect.pixels[i] - off.indirect.pixels[i];
        added_twice[i % 4] += twice.indirect.pixels[i] - off.indirect.pixels[i];
    }
    for (int c = 0; c < 3; ++c) {
        EXPECT_GT(added[c], 0.0) << c;
        EXPECT_NEAR(added_twice[c] / added[c], 2.0, 0.01) << c;
    }
    EXPECT_GT(added[2] / added[0], 1.5) << "the sky is bluer than it is red";
    EXPECT_GT(mean_rgb(on.indirect), mean_rgb(off.indirect));
}

TEST_F(Sky, ANegativeNonFiniteOrTooBrightSkyIsANamedError) {
    const scene::Scene atrium = scene::atrium();
    // 1e5 W/(m^2 sr): pi 1e5 W/m^2 on an open floor, past what the frame's 16-bit floats hold.
    for (float bad : {-1.0f, NAN, INFINITY, 1e5f}) {
        try {
            atrium_frame(context(), atrium, true, glm::vec3(0.1f, bad, 0.1f));
            FAIL() << "accepted a sky radiance of " << bad;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("FrameInputs::sky_radiance"), std::string::npos)
                << e.what();
        }
    }
}

TEST_F(Sky, ARegistryBuildTakesTheSkyAsAStageAndTheResolveAsksForIt) {
    CornellRegistry c(context());
    c.gi.settings.sky_light = true;
    c.inputs.sky_radiance = glm::vec3(1.0f);
    const auto build = [&](bool with_sky) {
        c.run(pipelines(), [&](rg::RenderGraph& graph) {
            c.registry.build(graph, "gi.sky", with_sky ? "on" : "off");
            c.registry.build(graph, "gi", "compute-gather");
        });
    };
    EXPECT_NO_THROW(build(true));
    try {
        build(false);
        FAIL() << "the resolve was set up without the sky volume";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("'gi.sky'"), std::string::npos) << e.what();
    }
}

TEST_F(Sky, FogAttenuatesTheFrameAndScattersTheSunAsTheAnalyticMediumDoes) {
    // Open ground under a sun straight above, seen from 1.5 m up; the LPV's light taken out
    // (GI intensity 0), so the fog scatters the sun alone and is sunlit everywhere above the
    // ground. A pixel whose surface lies d away then holds
    //     frame e^(-sigma d) + E / (4 pi) (1 - e^(-sigma d)) V,
    // V = 1 but where the ray's end, in the last half cell above the ground, reads cells below it.
    const scene::Scene s = carport(false);
    scene::Camera camera;
    camera.position = glm::vec3(-10.0f, 1.5f, 0.0f);
    camera.forward = glm::normalize(glm::vec3(1.0f, -0.25f, 0.0f));
    camera.up =
        glm::normalize(glm::cross(glm::cross(camera.forward, glm::vec3(0, 1, 0)), camera.forward));
    camera.vertical_fov = 0.9f;
    camera.zfar = 200.0f;
    const float sigma = 0.05f;
    const auto render = [&](float fog, std::vector<std::string> layers,
                            lpv::Resolve resolve = lpv::Resolve::Half) {
        samples::Renderer r(context(), s);
        r.settings.lpv.resolve = resolve;  // the fog's march too
        r.settings.width = 96;
        r.settings.height = 64;
        r.settings.lpv.intensity = 0.0f;
        r.settings.lpv.cell_size = 1.0f;
        r.settings.lpv.fog = fog;
        r.render(camera, s.lights[0], layers);
        std::vector<img::Image> out;
        for (const auto& l : layers) out.push_back(r.layer(l));
        bool has_fog_node = false;
        for (const auto& t : r.timings()) has_fog_node |= t.name == "lpv.fog";
        EXPECT_EQ(has_fog_node, fog > 0.0f);
        if (fog > 0.0f) {
            // The same frame again reuses the volumes, the march's source among them: it runs
            // the march alone (no lpv.fog.source) and gives the same image.
            r.render(camera, s.lights[0], layers);
            std::vector<std::string> nodes;
            for (const auto& t : r.timings()) nodes.push_back(t.name);
            EXPECT_TRUE(std::count(nodes.begin(), nodes.end(), "lpv.fog") == 1);
            EXPECT_TRUE(std::count(nodes.begin(), nodes.end(), "lpv.fog.source") == 0);
            for (size_t i = 0; i < layers.size(); ++i) {
                EXPECT_TRUE(r.layer(layers[i]).pixels == out[i].pixels) << layers[i];
            }
        }
        return out;
    };
    const auto clear = render(0.0f, {"final", "depth"});
    // The march at every pixel, and at one of every 2x2 block with each pixel's own attenuation.
    for (lpv::Resolve resolve : {lpv::Resolve::Full, lpv::Resolve::Half}) {
        SCOPED_TRACE(resolve == lpv::Resolve::Half ? "half resolution" : "full resolution");
        const auto foggy = render(sigma, {"final"}, resolve);
        const scene::CameraMatrices m = scene::camera_matrices(camera, 96.0f / 64.0f);
        const float e = s.lights[0].irradiance;
        size_t pixels = 0;
        double worst = 0.0;
        for (uint32_t y = 0; y < 64; ++y) {
            for (uint32_t x = 0; x < 96; ++x) {
                const float depth = clear[1].at(x, y)[0];
                if (depth >= 1.0f) continue;  // the background
                const float d = glm::distance(pixel_position(m.inv_view_proj, x, y, 96, 64, depth),
                                              camera.position);
                const float t = std::exp(-sigma * d);
                for (int c = 0; c < 3; ++c) {
                    const float frame = clear[0].at(x, y)[c], fogged = foggy[0].at(x, y)[c];
                    ASSERT_TRUE(std::isfinite(fogged));
                    const double v = (fogged - frame * t) / (e / (4.0f * kPi) * (1.0f - t));
                    worst = std::max(worst, std::abs(v - 1.0));
                    EXPECT_GT(v, 0.85) << x << "," << y << " d " << d;
                    EXPECT_LT(v, 1.02) << x << "," << y << " d " << d;
                }
                ++pixels;
            }
        }
        std::printf(
            "fog over open ground: %zu pixels, in-scattered sun within %.1f %% of the "
            "analytic medium's\n",
            pixels, 100.0 * worst);
        EXPECT_GT(pixels, 1000u);
    }
}

TEST_F(Sky, FogOutsideItsRangeIsANamedError) {
    lpv::Settings s;
    for (float bad : {-0.1f, 11.0f, float(NAN)}) {
        s.fog = bad;
        try {
            lpv::validate(s);
            FAIL() << "accepted fog " << bad;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("fog"), std::string::npos) << e.what();
        }
    }
}

}  // namespace
}  // namespace eng::test
