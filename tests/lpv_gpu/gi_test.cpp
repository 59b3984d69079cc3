// The LPV on the device: flux invariants, occlusion, cascades and what it does to real scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>

#include "../lpv/occlusion_scene.hpp"
#include "engine/image/image_files.hpp"
#include "engine/scene/builtin.hpp"
#include "engine/scene/gltf.hpp"
#include "gpu_fixture.hpp"
#include "image_compare.hpp"
#include "lpv_gpu_util.hpp"
#include "samples/renderer.hpp"

namespace eng::test {
namespace {

class Gi : public GpuTest {};

// Total flux per channel of a captured 3D SH volume (f32): 2 sqrt(pi) * sum of DC coefficients.
double volume_flux(const rg::ImageReadback& rb) {
    const size_t cells = rb.size() / sizeof(glm::vec4);
    std::vector<glm::vec4> v(cells);
    std::memcpy(v.data(), rb.data(), rb.size());
    double dc = 0;
    for (const auto& c : v) dc += c.x;
    return dc * lpv::shared::LPV_DC_TO_FLUX;
}

samples::RenderSettings cornell_settings(uint32_t w = 160, uint32_t h = 120) {
    samples::RenderSettings s;
    s.width = w;
    s.height = h;
    s.lpv.format = lpv::VolumeFormat::Float32;
    return s;
}

TEST_F(Gi, InjectedFluxDoesNotDependOnTheRsmSize) {
    // Flux per RSM texel is albedo x irradiance x texel area, so the total is the sunlight the
    // scene reflects whatever the RSM resolution; what the resolution changes is how finely the
    // borders of sunlit areas are sampled. One cascade holds the whole atrium, so no VPL is lost.
    const scene::Scene atrium = scene::atrium();
    samples::Renderer r(context(), atrium);
    r.settings = cornell_settings();
    r.settings.lpv.cascades = 1;
    r.settings.lpv.cell_size = 1.0f;
    r.settings.lpv.propagations = 0;
    std::vector<double> flux;
    for (uint32_t size : {32u, 64u, 128u, 256u, 512u}) {
        r.settings.lpv.rsm_size = size;
        r.render(atrium.cameras[0], atrium.lights[0], {"lpv.injected.r"});
        // The volumes hold flux relative to the sun's peak irradiance: times it, watts.
        flux.push_back(volume_flux(r.readback("lpv.injected.r")) * r.lpv().volume_scale());
        std::printf("RSM %3u^2: injected flux (red) %.4f W\n", size, flux.back());
    }
    // At 32^2 a texel is 1 m of the atrium: the borders of sunlit areas are sampled to within
    // half a texel, and those errors mostly cancel along the long shadow edges (measured: 0.3 %
    // between 32^2 and 512^2). 1 % covers that; a resolution-dependent flux (forgetting the
    // texel area, or counting texels) would be off by 4x per step.
    for (size_t i = 0; i + 1 < flux.size(); ++i) EXPECT_NEAR(flux[i] / flux.back(), 1.0, 0.01) << i;
    // Order of magnitude: irradiance pi on a few hundred m^2 of albedo ~0.5.
    EXPECT_GT(flux.back(), 100.0);
    EXPECT_LT(flux.back(), 5000.0);
}

TEST_F(Gi, OneStepInAnOpenVolumeKeepsTheFluxToTheQuadratureError) {
    // Derivation in tests/lpv/propagation_test.cpp: one step emits the 30-face quadrature of the
    // clamped 2-band lobe, between 1.11362 and 1.14091 times the VPL's flux for any normal, and
    // the clamp's compensation (8/9 for a VPL's lobe) brings that to [0.9899, 1.0142].
    mod::Registry registry;
    auto& module = registry.add<lpv::LpvModule>(context());
    module.settings.propagations = 1;
    module.settings.occlusion = false;
    for (const glm::vec3 n : {glm::vec3(0, 1, 0), glm::normalize(glm::vec3(1, 2, -3)),
                              glm::normalize(glm::vec3(-1, -1, 1))}) {
        RandomVolume v{lpv::ShGrid(32, 1.0f, glm::vec3(0.0f)),
                       lpv::GvGrid(32, 1.0f, glm::vec3(0.0f))};
        const lpv::Vpl vpl{glm::vec3(16.0f), n, glm::vec3(1.0f)};
        lpv::inject_vpls(v.injected, std::span(&vpl, 1));
        const lpv::ShGrid acc =
            run_propagation(context(), pipelines(), module, registry, "compute-gather", v);
        const double step = lpv::total_flux(acc).r - 1.0;  // accumulation = injected (1 W) + step
        EXPECT_GE(step, 1.11362 * 8.0 / 9.0 - 1e-4) << n.x << "," << n.y << "," << n.z;
        EXPECT_LE(step, 1.14091 * 8.0 / 9.0 + 1e-4) << n.x << "," << n.y << "," << n.z;
    }
}

TEST_F(Gi, ACoveredWallBlocksAllLightAndADoorwayLetsItThrough) {
    mod::Registry registry;
    auto& module = registry.add<lpv::LpvModule>(context());
    module.settings.propagations = lpv::test::kOcclusionIterations;
    auto run = [&](const lpv::GvGrid& gv, bool occlusion) {
        module.settings.occlusion = occlusion;
        return run_propagation(context(), pipelines(), module, registry, "compute-gather",
                               RandomVolume{lpv::test::occlusion_source(), gv});
    };
    const lpv::test::Hole door{11, 14};
    const double open =
        lpv::test::region_flux(run(lpv::test::occlusion_wall(), false), lpv::test::kWallX);
    const double solid =
        lpv::test::region_flux(run(lpv::test::occlusion_wall(), true), lpv::test::kWallX);
    const double doorway =
        lpv::test::region_flux(run(lpv::test::occlusion_wall(door), true), lpv::test::kWallX);
    std::printf("behind the wall: %.3f of the unoccluded flux; with a doorway %.3f\n", solid / open,
                doorway / open);
    // Every path behind the wall crosses a covered face (tests/lpv/occlusion_test.cpp).
    EXPECT_EQ(solid, 0.0);
    EXPECT_GT(doorway, 0.1 * open);
}

std::vector<glm::vec4> cells_of(const rg::ImageReadback& rb) {
    std::vector<glm::vec4> v(rb.size() / sizeof(glm::vec4));
    std::memcpy(v.data(), rb.data(), rb.size());
    return v;
}

TEST_F(Gi, CascadesStayPutForSubCellMovesAndShiftByWholeCells) {
    // Cells small enough that cascade 0 is not clamped into the scene along Z.
    const scene::Scene atrium = scene::atrium();
    samples::Renderer r(context(), atrium);
    r.settings = cornell_settings();
    r.settings.lpv.cell_size = 0.25f;
    r.settings.lpv.reuse = false;  // rebuilt: the placement, not the kept copy, is under test
    const uint32_t n = r.settings.lpv.grid, width = n * r.settings.lpv.cascades;
    scene::Camera camera = atrium.cameras[0];
    const float cell = r.settings.lpv.cell_size;
    camera.position.z = 4.0f * cell + 0.1f * cell;  // well inside a cell
    auto render = [&](float dz) {
        scene::Camera c = camera;
        c.position.z += dz;
        r.render(c, atrium.lights[0], {"lpv.accum.r"});
        return std::pair{cells_of(r.readback("lpv.accum.r")), r.lpv().cascades()};
    };
    const auto [a, cascades_a] = render(0.0f);
    const auto [b, cascades_b] = render(0.7f * cell);  // less than one cell of cascade 0
    for (size_t c = 0; c < cascades_a.size(); ++c)
        EXPECT_EQ(cascades_a[c].origin, cascades_b[c].origin) << c;
    // The same volume: the same VPLs and geometry in the same cells. Not bit-exact on every device:
    // the injection's float atomics add in no fixed order, so allow their rounding (1e-5 of the
    // largest coefficient; a moved cascade or RSM changes cells by far more).
    float largest = 0, differ = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        for (int k = 0; k < 4; ++k) {
            largest = std::max(largest, std::abs(b[i][k]));
            const float d = std::abs(a[i][k] - b[i][k]);
            differ =
                std::isfinite(d) ? std::max(differ, d) : std::numeric_limits<float>::infinity();
        }
    }
    EXPECT_LE(differ, 1e-5f * largest) << "a sub-cell camera move changed the light volume";

    const auto [s, cascades_s] = render(2.0f * cell);  // two whole cells of cascade 0
    EXPECT_EQ(cascades_s[0].origin, cascades_a[0].origin + glm::vec3(0, 0, 2.0f * cell));
    // Cascade 0's content moves with it: cell z of the shifted volume is cell z + 2 of the first.
    // The RSM is resampled at the moved cube (not a whole number of its texels), so compare the
    // overlap with a tolerance, and against the unshifted comparison it must beat.
    double shifted = 0, unshifted = 0, scale = 0;
    for (uint32_t z = 0; z + 2 < n; ++z) {
        for (uint32_t y = 0; y < n; ++y) {
            for (uint32_t x = 0; x < n; ++x) {
                const size_t moved = x + size_t(width) * (y + size_t(n) * z);
                const size_t before = x + size_t(width) * (y + size_t(n) * (z + 2));
                shifted += std::abs(s[moved].x - a[before].x);
                unshifted += std::abs(s[moved].x - a[moved].x);
                scale += std::abs(a[before].x);
            }
        }
    }
    std::printf(
        "cascade 0 after a 2-cell move: shifted difference %.3f, unshifted %.3f (relative L1)\n",
        shifted / scale, unshifted / scale);
    EXPECT_LT(shifted / scale, 0.1);
    EXPECT_LT(shifted, 0.5 * unshifted);
}

TEST_F(Gi, CornellFloorIsRedderByTheRedWallAndGiBrightensTheShadows) {
    const scene::Scene cornell = scene::cornell_box();
    samples::Renderer r(context(), cornell);
    r.settings = cornell_settings(160, 120);
    r.render(cornell.cameras[0], cornell.lights[0], {"indirect", "direct", "final"});
    const img::Image indirect = r.layer("indirect"), direct = r.layer("direct"),
                     final = r.layer("final");
    img::write_png(output_dir() / "cornell_indirect.png", indirect, {8.0f, img::ToneMap::Clamp});
    // Floor points near the red (left, x < 0) and green (right) walls, from the reference
    // tracer's camera: mean colour of the floor pixels within 8 cm of each wall.
    const auto m = scene::camera_matrices(cornell.cameras[0], 160.0f / 120.0f);
    double red_side[3] = {0, 0, 0}, green_side[3] = {0, 0, 0};
    int red_n = 0, green_n = 0;
    const float half = 0.278f;
    for (uint32_t y = 0; y < 120; ++y) {
        for (uint32_t x = 0; x < 160; ++x) {
            // Intersect the pixel's ray with the floor plane y = 0.
            const glm::vec2 ndc((x + 0.5f) / 160 * 2 - 1, (y + 0.5f) / 120 * 2 - 1);
            const glm::vec4 far = m.inv_view_proj * glm::vec4(ndc, 1, 1);
            const glm::vec3 d = glm::normalize(glm::vec3(far) / far.w - m.position);
            if (d.y >= -1e-3f) continue;
            const glm::vec3 p = m.position + d * (-m.position.y / d.y);
            if (p.z > -0.05f || p.z < -0.5f) continue;
            const float* px = indirect.at(x, y);
            if (p.x < -half + 0.08f && p.x > -half) {
                for (int c = 0; c < 3; ++c) red_side[c] += px[c];
                ++red_n;
            } else if (p.x > half - 0.08f && p.x < half) {
                for (int c = 0; c < 3; ++c) green_side[c] += px[c];
                ++green_n;
            }
        }
    }
    ASSERT_GT(red_n, 10);
    ASSERT_GT(green_n, 10);
    const double red_ratio = red_side[0] / std::max(red_side[1], 1e-12);
    const double green_ratio = green_side[0] / std::max(green_side[1], 1e-12);
    std::printf("floor red/green ratio: by the red wall %.3f, by the green wall %.3f\n", red_ratio,
                green_ratio);
    EXPECT_GT(red_ratio, 1.2 * green_ratio);
    // GI brightens what direct light leaves in shadow: pixels with (almost) no direct light get
    // indirect light.
    double shadow_final = 0, shadow_direct = 0;
    int shadow_n = 0;
    for (size_t i = 0; i < direct.pixels.size() / 4; ++i) {
        if (direct.pixels[i * 4] < 1e-4f && final.pixels[i * 4] > 0.0f) {
            shadow_final += final.pixels[i * 4];
            shadow_direct += direct.pixels[i * 4];
            ++shadow_n;
        }
    }
    ASSERT_GT(shadow_n, 1000);
    EXPECT_GT(shadow_final / shadow_n, shadow_direct / shadow_n + 1e-3);
}

TEST_F(Gi, DampingNeverBrightensTheIndirectLightAndDimsSomeOfIt) {
    // Damping (a build of its own of the resolve) scales each pixel's light by the ratio of the
    // light half a cell in front of it to the light at it, clamped to 1: it never brightens.
    const scene::Scene cornell = scene::cornell_box();
    samples::Renderer r(context(), cornell);
    r.settings = cornell_settings(160, 120);
    r.render(cornell.cameras[0], cornell.lights[0], {"indirect"});
    const img::Image plain = r.layer("indirect");
    r.settings.lpv.damping = true;
    r.render(cornell.cameras[0], cornell.lights[0], {"indirect"});
    const img::Image damped = r.layer("indirect");
    ASSERT_EQ(plain.pixels.size(), damped.pixels.size());
    double plain_sum = 0, damped_sum = 0, brighter = 0;
    for (size_t i = 0; i < plain.pixels.size(); ++i) {
        if (i % 4 == 3) continue;
        ASSERT_TRUE(std::isfinite(damped.pixels[i])) << "pixel value " << i;
        plain_sum += plain.pixels[i];
        damped_sum += damped.pixels[i];
        brighter = std::max(brighter, double(damped.pixels[i] - plain.pixels[i]));
    }
    std::printf("damped / plain indirect: %.4f, largest brightening %.3g\n", damped_sum / plain_sum,
                brighter);
    EXPECT_LE(brighter, 1e-3 * plain_sum / double(plain.pixels.size()));
    EXPECT_LT(damped_sum, 0.99 * plain_sum);
    EXPECT_GT(damped_sum, 0.3 * plain_sum);
}

TEST_F(Gi, TheHalfResolutionResolveMatchesTheFullOneOnItsSamplesAndAlongSurfaces) {
    // Resolve::Half resolves the top-left pixel of every 2x2 block (irradiance stored as f16) and
    // interpolates the others along surfaces. Stated tolerances: on its samples 2e-3 relative
    // (f16 rounding, 2^-11, of the irradiance; measured below); elsewhere the mean indirect light
    // within 1 % and 99 % of the pixels within 5 % of the full image's 99th-percentile value (the
    // interpolation error at edges and creases, where a pixel's 2x2 block straddles surfaces;
    // measured 2.5 % at 640x360, and 14 % at 160x120, where a large share of the pixels lie on
    // such edges: the mode is for screen resolutions; and along the LPV's cell boundaries, where
    // the full resolve's plane-weighted trilinear steps slightly and the interpolation does
    // not). Odd sizes: the last row and column have
    // samples of their own.
    for (const auto& [w, h] : {std::pair{640u, 360u}, std::pair{641u, 361u}}) {
        const scene::Scene atrium = scene::atrium();
        samples::Renderer r(context(), atrium);
        r.settings = cornell_settings(w, h);
        r.settings.lpv.resolve = lpv::Resolve::Full;
        r.render(atrium.cameras[0], atrium.lights[0], {"indirect"});
        const img::Image full = r.layer("indirect");
        r.settings.lpv.resolve = lpv::Resolve::Half;
        r.render(atrium.cameras[0], atrium.lights[0], {"indirect"});
        const img::Image half = r.layer("indirect");
        std::vector<double> values, differences;
        double full_sum = 0, half_sum = 0, worst_sample = 0;
        for (uint32_t y = 0; y < h; ++y) {
            for (uint32_t x = 0; x < w; ++x) {
                for (int c = 0; c < 3; ++c) {
                    const double a = full.at(x, y)[c], b = half.at(x, y)[c];
                    ASSERT_TRUE(std::isfinite(b)) << x << ", " << y;
                    full_sum += a;
                    half_sum += b;
                    values.push_back(a);
                    differences.push_back(std::abs(a - b));
                    if (x % 2 == 0 && y % 2 == 0 && a > 1e-4) {
                        worst_sample = std::max(worst_sample, std::abs(a - b) / a);
                    }
                }
            }
        }
        img::Image difference(w, h);
        for (size_t i = 0; i < difference.pixels.size(); ++i) {
            difference.pixels[i] = i % 4 == 3 ? 1.0f : std::abs(full.pixels[i] - half.pixels[i]);
        }
        img::write_png(output_dir() / fmt::format("half_resolve_difference_{}x{}.png", w, h),
                       difference, {8.0f, img::ToneMap::Clamp});
        auto percentile = [](std::vector<double> v, double p) {
            std::sort(v.begin(), v.end());
            return v[size_t(p * double(v.size() - 1))];
        };
        const double scale = percentile(values, 0.99), p99 = percentile(differences, 0.99);
        std::printf(
            "%ux%u: half / full mean %.4f, samples within %.2g, 99 %% within %.3g of the "
            "99th percentile\n",
            w, h, half_sum / full_sum, worst_sample, p99 / scale);
        EXPECT_GT(full_sum, 0.0);
        EXPECT_NEAR(half_sum / full_sum, 1.0, 0.01);
        EXPECT_LE(worst_sample, 2e-3);
        EXPECT_LE(p99, 0.05 * scale);
    }
}

TEST_F(Gi, TheFourVariantsRenderTheAtriumAlike) {
    // Same maths, different schedules: gather vs scatter sum the same terms in another order,
    // the graphics forms round every blend to the f16 targets (the default format) where compute
    // rounds once per pass. Stated tolerance: no pixel of the final frame differs by more than
    // 1 % of the frame's brightest value (measured at most 0.47 %), and the indirect layers'
    // means agree within 2.5 % (measured with 16 propagations: compute scatter +0.5 %, which
    // keeps its iterations in f32 buffers; graphics scatter -1.6 %, which blends 6 small
    // contributions per cell and iteration into f16 targets, where adds below half an ulp of the
    // accumulation are lost, and loses more the more iterations it blends).
    // Also with two bounces (Settings::bounces): the second propagates with the same variant.
    for (uint32_t bounces : {1u, 2u}) {
        SCOPED_TRACE(bounces == 1 ? "one bounce" : "two bounces");
        const scene::Scene atrium = scene::atrium();
        samples::Renderer r(context(), atrium);
        r.settings.width = 160;
        r.settings.height = 90;
        r.settings.lpv.bounces = bounces;
        std::map<std::string, std::pair<img::Image, img::Image>> frames;
        for (const char* v :
             {"compute-gather", "compute-scatter", "graphics-gather", "graphics-scatter"}) {
            lpv::apply_variant(r.settings.lpv, v);
            r.render(atrium.cameras[0], atrium.lights[0], {"final", "indirect"});
            frames[v] = {r.layer("final"), r.layer("indirect")};
            img::write_png(output_dir() / (std::string(v) + ".png"), frames[v].first);
        }
        const auto& [ref_final, ref_indirect] = frames["compute-gather"];
        float peak = 0;
        for (size_t i = 0; i < ref_final.pixels.size(); ++i) {
            if (i % 4 != 3) peak = std::max(peak, ref_final.pixels[i]);
        }
        const img::Mean ref_mean = img::mean(ref_indirect);
        for (const auto& [name, images] : frames) {
            if (name == "compute-gather") continue;  // the reference itself
            const img::Difference d = img::compare(images.first, ref_final, 0.01f * peak);
            const img::Mean m = img::mean(images.second);
            std::printf(
                "%-16s vs compute-gather: max difference %.2e (%.4f %% of peak), indirect mean "
                "%.6f vs "
                "%.6f\n",
                name.c_str(), d.max_abs, 100.0 * d.max_abs / peak, m.g, ref_mean.g);
            EXPECT_TRUE(images_match(images.first, ref_final, 0.01f * peak, 0.0, "variant_" + name))
                << name;
            EXPECT_NEAR(m.g / ref_mean.g, 1.0, 0.025) << name;
        }
    }
}

TEST_F(Gi, TheResolveMatchesTheCpuReferenceAtEveryPixelWithAndWithoutTheEmitterMask) {
    // The Cornell box with one f32 cascade: the indirect layer against lpv::resolve of the read
    // back accumulation at each pixel's position and normal (and the albedo, like resolve.comp),
    // with the emitter mask on (the default) and off. The GPU filters the volumes in hardware,
    // with trilinear weights quantized to its sub-texel precision (8 bits on lavapipe): ~0.4 %
    // of a pixel's light; stated 2 % + 1e-3 of the mean. The floor's pixels read the floors'
    // volumes (Settings::floor_volumes, lpv::shared::is_floor), read back beside them.
    const scene::Scene cornell = scene::cornell_box();
    double means[2] = {0, 0};
    for (const bool mask : {true, false}) {
        samples::Renderer r(context(), cornell);
        r.settings = cornell_settings(160, 120);
        r.settings.lpv.resolve = lpv::Resolve::Full;  // every pixel resolved, as the CPU does
        r.settings.lpv.cascades = 1;
        r.settings.lpv.emitter_mask = mask;
        r.render(cornell.cameras[0], cornell.lights[0],
                 {"indirect", "albedo", "normal", "depth", "lpv.accum.r", "lpv.accum.g",
                  "lpv.accum.b", "lpv.accum.m", "lpv.floor.accum.r", "lpv.floor.accum.g",
                  "lpv.floor.accum.b", "lpv.floor.accum.m", "lpv.gv", "lpv.gv.offset"});
        const lpv::CascadeGrid& cascade = r.lpv().cascades()[0];
        lpv::ShGrid acc(int(cascade.n), cascade.cell_size, cascade.origin);
        lpv::ShGrid floor_acc(int(cascade.n), cascade.cell_size, cascade.origin);
        const char* names[4] = {"lpv.accum.r", "lpv.accum.g", "lpv.accum.b", "lpv.accum.m"};
        const char* floor_names[4] = {"lpv.floor.accum.r", "lpv.floor.accum.g", "lpv.floor.accum.b",
                                      "lpv.floor.accum.m"};
        for (int c = 0; c < 4; ++c) {
            *acc.channels()[size_t(c)] = cells_of(r.readback(names[c]));
            *floor_acc.channels()[size_t(c)] = cells_of(r.readback(floor_names[c]));
        }
        // The floors' volumes hold less light than the whole: the sunlit floor's is not in them.
        double all_dc = 0.0, floor_dc = 0.0;
        for (size_t i = 0; i < acc.g.size(); ++i) {
            all_dc += acc.g[i].x;
            floor_dc += floor_acc.g[i].x;
        }
        EXPECT_GT(floor_dc, 0.0);
        EXPECT_LT(floor_dc, 0.9 * all_dc);
        size_t floor_pixels = 0;
        lpv::GvGrid gv(int(cascade.n), cascade.cell_size, cascade.origin);
        gv.coverage = cells_of(r.readback("lpv.gv"));
        gv.offset = cells_of(r.readback("lpv.gv.offset"));
        const img::Image ours = r.layer("indirect"), albedo = r.layer("albedo"),
                         normal = r.layer("normal"), depth = r.layer("depth");
        const auto m = scene::camera_matrices(cornell.cameras[0], 160.0f / 120.0f);
        img::Image expected(ours.width, ours.height);
        for (uint32_t y = 0; y < ours.height; ++y) {
            for (uint32_t x = 0; x < ours.width; ++x) {
                float* e = expected.at(x, y);
                e[3] = 1.0f;
                const float d = depth.at(x, y)[0];
                if (d >= 1.0f) continue;
                const glm::vec3 p =
                    pixel_position(m.inv_view_proj, x, y, ours.width, ours.height, d);
                const glm::vec3 q = (p - cascade.origin) / cascade.cell_size;
                const glm::vec3 border = glm::min(q, glm::vec3(float(cascade.n)) - q);
                if (std::min({border.x, border.y, border.z}) < 1.0f) continue;  // outside
                const glm::vec3 n = glm::normalize(
                    glm::vec3(normal.at(x, y)[0], normal.at(x, y)[1], normal.at(x, y)[2]));
                const bool is_floor = lpv::shared::is_floor(n);
                floor_pixels += is_floor;
                const glm::vec3 irradiance =
                    lpv::resolve(is_floor ? floor_acc : acc, gv, p, n, mask) *
                    r.lpv().volume_scale();
                const float* a = albedo.at(x, y);
                for (int c = 0; c < 3; ++c)
                    e[c] = a[c] * (1.0f - a[3]) * lpv::shared::LPV_INV_PI * irradiance[c];
            }
        }
        const img::Mean mean = img::mean(expected);
        const double scale = (mean.r + mean.g + mean.b) / 3.0;
        size_t bad = 0, lit = 0;
        double worst = 0;
        for (size_t i = 0; i < ours.pixels.size(); ++i) {
            if (i % 4 == 3) continue;
            const double a = ours.pixels[i], b = expected.pixels[i];
            const double ratio = std::abs(a - b) / (0.02 * std::abs(b) + 1e-3 * scale);
            worst = std::isfinite(ratio) ? std::max(worst, ratio)
                                         : std::numeric_limits<double>::infinity();
            bad += !(ratio <= 1.0);
            lit += b > 0.0;
        }
        std::printf(
            "resolve vs the CPU reference, emitter mask %s: worst pixel %.3g of the tolerance, %zu "
            "over, %zu lit\n",
            mask ? "on" : "off", worst, bad, lit);
        EXPECT_GT(lit, 10000u) << mask;
        EXPECT_GT(floor_pixels, 1000u) << mask;
        EXPECT_EQ(bad, 0u) << mask;
        means[mask ? 0 : 1] = scale;
    }
    // Off, the sunlit floor lights itself too (README: the mask's row): more light, not the same.
    std::printf("mean indirect light, mask off / on: %.3f\n", means[1] / means[0]);
    EXPECT_GT(means[1], 1.1 * means[0]);
}

}  // namespace
}  // namespace eng::test
