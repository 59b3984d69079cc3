// Graphics injection (lpv.inject.graphics: points with additive blending) against compute
// injection (lpv.inject.compute: atomics) on the Cornell box, through the whole frame of
// samples::Renderer (direct G-buffer, RSM, voxelization, injection, propagation, resolve), f32
// volumes (and once f16, the default, with its own tolerance); and the voxelized geometry volume
// against the faces a quad covers.
//
// Both injections evaluate the same maths in single precision on the same VPLs; only the order
// of the additions differs (float atomics against blending in primitive order), so the injected
// SH and masks agree to rounding: relative to the largest coefficient, 1e-4 (as the propagation
// tests). The accumulated light of the graphics variants, which starts from these volumes,
// matches the compute variant's to the same tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <tuple>

#include "engine/scene/builtin.hpp"
#include "gpu_fixture.hpp"
#include "lpv/cascades.hpp"
#include "lpv/cpu_reference.hpp"
#include "lpv_gpu_util.hpp"
#include "samples/renderer.hpp"

namespace eng::test {
namespace {

const std::vector<std::string> kSh = {"lpv.injected.r", "lpv.injected.g", "lpv.injected.b",
                                      "lpv.injected.m"};
const std::vector<std::string> kAccum = {"lpv.accum.r", "lpv.accum.g", "lpv.accum.b",
                                         "lpv.accum.m"};
const std::vector<std::string> kFloor = {"lpv.floor.accum.r", "lpv.floor.accum.g",
                                         "lpv.floor.accum.b", "lpv.floor.accum.m"};
const std::string kGv = "lpv.gv";

// R, G, B and the emitter mask of the injected and accumulated light, the GV, and the floors'
// accumulated light (Settings::floor_volumes, on by default).
struct Frame {
    std::vector<glm::vec4> sh[4], gv, accum[4], floor[4];
};

std::vector<glm::vec4> cells(const rg::ImageReadback& rb) {
    std::vector<glm::vec4> out(rb.size() / sizeof(glm::vec4));
    std::memcpy(out.data(), rb.data(), out.size() * sizeof(glm::vec4));
    return out;
}

// The frame's volumes with the renderer's settings.
Frame render(samples::Renderer& r, const scene::Scene& s) {
    std::vector<std::string> capture = kSh;
    capture.push_back(kGv);
    capture.insert(capture.end(), kAccum.begin(), kAccum.end());
    const bool floor = r.settings.lpv.floor_volumes;
    if (floor) capture.insert(capture.end(), kFloor.begin(), kFloor.end());
    r.render(s.cameras[0], s.lights[0], capture);
    Frame f;
    for (int c = 0; c < 4; ++c) {
        f.sh[c] = cells(r.readback(kSh[c]));
        f.accum[c] = cells(r.readback(kAccum[c]));
        if (floor) f.floor[c] = cells(r.readback(kFloor[c]));
    }
    f.gv = cells(r.readback(kGv));
    return f;
}

// The frame's volumes with GI variant `variant` (graphics-* inject with lpv.inject.graphics,
// compute-* with lpv.inject.compute).
Frame render(samples::Renderer& r, const scene::Scene& s, const std::string& variant) {
    lpv::apply_variant(r.settings.lpv, variant);
    return render(r, s);
}

// max |a - b| over every coefficient, divided by max |b|; infinite on a NaN or an infinity (which
// std::max would drop), a size mismatch or an all-zero reference (two black volumes would
// compare equal and say nothing).
double relative_error(const std::vector<glm::vec4>* a, const std::vector<glm::vec4>* b,
                      int channels) {
    double diff = 0, ref = 0;
    for (int c = 0; c < channels; ++c) {
        if (a[c].size() != b[c].size()) return std::numeric_limits<double>::infinity();
        for (size_t i = 0; i < a[c].size(); ++i) {
            for (int k = 0; k < 4; ++k) {
                const double x = a[c][i][k], y = b[c][i][k];
                if (!std::isfinite(x) || !std::isfinite(y)) {
                    return std::numeric_limits<double>::infinity();
                }
                diff = std::max(diff, std::abs(x - y));
                ref = std::max(ref, std::abs(y));
            }
        }
    }
    return ref > 0 ? diff / ref : std::numeric_limits<double>::infinity();
}

// A 160x120 frame with volumes in `format`.
void small_frame(samples::Renderer& r, lpv::VolumeFormat format) {
    r.settings.width = 160;
    r.settings.height = 120;
    r.settings.lpv.format = format;
}

// The world position of texel (x, y) of cascade c's tile of an image of tiles `tile` texels
// wide side by side along X (x counted from the tile's first column; rows beyond `tile` are
// the VPL images' further slots of the same blocks), at light-view depth d, `offset` texels
// from the texel's centre (the VPL images' alphas; none in the rendered RSM): as rsm_vpls.comp
// and lpv/inject_point.glsl reconstruct it.
glm::vec3 rsm_texel_position(const lpv::Uniforms& u, uint32_t c, uint32_t x, uint32_t y,
                             uint32_t tile, float d, glm::vec2 offset = glm::vec2(0.0f)) {
    const glm::vec2 uv = (glm::vec2(float(x), float(y % tile)) + 0.5f + offset) / float(tile);
    const glm::vec4 w = u.cascade[c].rsm_inv_view_proj * glm::vec4(uv * 2.0f - 1.0f, d, 1.0f);
    return glm::vec3(w) / w.w;
}

class Injection : public GpuTest {};

TEST_F(Injection, GraphicsInjectsTheCornellBoxLikeCompute) {
    const scene::Scene cornell = scene::cornell_box();
    samples::Renderer r(context(), cornell);
    small_frame(r, lpv::VolumeFormat::Float32);
    const Frame compute = render(r, cornell, "compute-gather");
    const Frame graphics = render(r, cornell, "graphics-gather");
    const double sh_error = relative_error(graphics.sh, compute.sh, 3);
    const double mask_error = relative_error(&graphics.sh[3], &compute.sh[3], 1);
    double dc = 0, mask = 0;
    size_t lit = 0;
    for (size_t i = 0; i < compute.sh[0].size(); ++i) {
        dc += compute.sh[0][i].x;
        mask += compute.sh[3][i].w;
        lit += compute.sh[0][i].x > 0.0f;
    }
    std::printf(
        "injection graphics vs compute: SH relative error %.3g, mask %.3g; %zu lit cells; red DC "
        "sum %.4g, mask luminance sum %.4g\n",
        sh_error, mask_error, lit, dc, mask);
    RecordProperty("sh_relative_error", std::to_string(sh_error));
    // The volumes really hold something.
    EXPECT_GT(lit, 10u);
    EXPECT_GT(dc, 0.0);
    EXPECT_GT(mask, 0.0);
    EXPECT_LT(sh_error, 1e-4);
    EXPECT_LT(mask_error, 1e-4);
    // Both variants voxelize the same geometry.
    EXPECT_EQ(graphics.gv, compute.gv);
}

// A validated device with everything the GI may use except `missing` (lavapipe has it all), so
// that the paths of devices without it run.
std::unique_ptr<vk::Context> device_without(vk::Feature missing) {
    vk::ContextDesc desc;
    desc.app_name = std::string("lpv without ") + vk::feature_name(missing);
    desc.validation = true;
    desc.requirements =
        lpv::device_requirements(lpv::Injection::Graphics, lpv::Propagator::GraphicsGather);
    std::erase(desc.requirements.optional_features, missing);
    auto context = std::make_unique<vk::Context>(desc);
    EXPECT_FALSE(context->has(missing)) << vk::feature_name(missing);
    return context;
}

TEST(InjectionFallback, WithoutLayeredVertexShadersTheGeometryShaderPlacesThePointsLikeCompute) {
    // lavapipe can write gl_Layer from a vertex shader, so every other test injects through
    // inject_points_layer.vert; a device made without shaderOutputLayer takes the geometry
    // shader (inject_points.vert + inject_rsm.geom), with and without translucency.
    const auto context = device_without(vk::Feature::ShaderOutputLayer);
    ASSERT_TRUE(context->has(vk::Feature::GeometryShader));
    const scene::Scene atrium = scene::atrium();
    samples::Renderer r(*context, atrium);
    small_frame(r, lpv::VolumeFormat::Float32);
    for (const bool translucency : {false, true}) {
        r.settings.lpv.translucency = translucency;
        const Frame compute = render(r, atrium, "compute-gather");
        const Frame graphics = render(r, atrium, "graphics-gather");
        const double sh_error = relative_error(graphics.sh, compute.sh, 4);
        double dc = 0;
        for (const glm::vec4& c : compute.sh[0]) dc += c.x;
        std::printf("geometry-shader injection (translucency %d) vs compute: %.3g\n",
                    int(translucency), sh_error);
        EXPECT_GT(dc, 0.0);
        EXPECT_LT(sh_error, 1e-4) << "translucency " << translucency;
    }
    context->wait_idle();
    EXPECT_EQ(context->validation().errors(), 0u);
}

TEST(InjectionFallback, WithoutFloatAtomicsAutoTakesFixedPointAndFloatIsRefusedByName) {
    // Settings::atomics = auto on a device without shaderBufferFloat32AtomicAdd: the fixed-point
    // injection, voxelization and scatter, the same integers as chosen explicitly on a device
    // that has float atomics (integer adds do not depend on their order).
    const auto context = device_without(vk::Feature::ShaderBufferFloat32AtomicAdd);
    // The comparison also renders on the shared device, which this plain TEST does not check
    // by itself (the GpuTest fixture does): its errors before and after.
    const uint32_t shared_errors = gpu().context->validation().errors();
    const scene::Scene cornell = scene::cornell_box();
    samples::Renderer fallback(*context, cornell);
    small_frame(fallback, lpv::VolumeFormat::Float32);
    ASSERT_EQ(fallback.settings.lpv.atomics, lpv::Atomics::Auto);
    const Frame automatic = render(fallback, cornell, "compute-scatter");
    samples::Renderer chosen(*gpu().context, cornell);
    small_frame(chosen, lpv::VolumeFormat::Float32);
    chosen.settings.lpv.atomics = lpv::Atomics::FixedPoint;
    const Frame fixed = render(chosen, cornell, "compute-scatter");
    double dc = 0;
    for (const glm::vec4& c : fixed.accum[0]) dc += c.x;
    EXPECT_GT(dc, 0.0);
    for (int c = 0; c < 4; ++c) {
        EXPECT_EQ(automatic.sh[c], fixed.sh[c]) << c;
        EXPECT_EQ(automatic.accum[c], fixed.accum[c]) << c;
    }
    EXPECT_EQ(automatic.gv, fixed.gv);
    fallback.settings.lpv.atomics = lpv::Atomics::Float;
    try {
        render(fallback, cornell, "compute-scatter");
        ADD_FAILURE() << "atomics = float ran on a device without float atomics";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("shaderBufferFloat32AtomicAdd"), std::string::npos)
            << e.what();
    }
    context->wait_idle();
    EXPECT_EQ(context->validation().errors(), 0u);
    gpu().context->wait_idle();
    EXPECT_EQ(gpu().context->validation().errors(), shared_errors);
}

TEST_F(Injection, GraphicsInjectsTheAtriumsTranslucentCurtainLikeCompute) {
    // With translucency the sheer curtain's far side is a second VPL per texel in both.
    const scene::Scene atrium = scene::atrium();
    samples::Renderer r(context(), atrium);
    small_frame(r, lpv::VolumeFormat::Float32);
    r.settings.lpv.translucency = true;
    const Frame compute = render(r, atrium, "compute-gather");
    const Frame graphics = render(r, atrium, "graphics-gather");
    r.settings.lpv.translucency = false;
    const Frame opaque = render(r, atrium, "compute-gather");
    const double sh_error = relative_error(graphics.sh, compute.sh, 4);
    std::printf("translucent atrium, graphics vs compute injection: %.3g\n", sh_error);
    EXPECT_LT(sh_error, 1e-4);
    EXPECT_GT(relative_error(compute.sh, opaque.sh, 3), 1e-3) << "the curtain passes light";
}

// (translucency, Settings::rsm_supersample)
class RsmReference : public Injection,
                     public ::testing::WithParamInterface<std::tuple<bool, uint32_t>> {};

TEST_P(RsmReference, ComputeInjectionMatchesTheCpuReferenceOfTheRsmsTexels) {
    // The atrium's RSM, as rendered, read back and turned into VPLs on the CPU with the same
    // maths as the GPU (the texel's depth through its cascade's inverse light view, its normal,
    // its flux; with translucency also its far side: the transmitted flux, the normal reversed);
    // at supersampling k > 1 every k x k block of them merged cell by cell by
    // lpv::merge_rsm_block, as lpv.rsm.vpls merges them; injected by lpv::inject_vpls into each
    // cascade's grid: the GPU's injected coefficients and masks must be the reference's, to
    // float atomics' rounding.
    const auto [translucency, supersample] = GetParam();
    const scene::Scene atrium = scene::atrium();
    samples::Renderer r(context(), atrium);
    small_frame(r, lpv::VolumeFormat::Float32);
    lpv::apply_variant(r.settings.lpv, "compute-gather");
    r.settings.lpv.translucency = translucency;
    r.settings.lpv.rsm_supersample = supersample;
    // 16 x 16 texels per VPL at 16^2 VPLs: blocks of more cells than their 16 slots, whose last
    // slot takes the rest.
    if (supersample == 16) r.settings.lpv.rsm_size = 16;
    std::vector<std::string> capture = kSh;
    for (const char* layer : {"lpv.rsm.flux", "lpv.rsm.normal", "lpv.rsm.depth"})
        capture.push_back(layer);
    if (translucency) capture.push_back("lpv.rsm.transmitted");
    r.render(atrium.cameras[0], atrium.lights[0], capture);
    const img::Image flux = r.layer("lpv.rsm.flux"), normal = r.layer("lpv.rsm.normal"),
                     depth = r.layer("lpv.rsm.depth");
    const img::Image transmitted = translucency ? r.layer("lpv.rsm.transmitted") : img::Image();
    const auto& cascades = r.lpv().cascades();
    const lpv::Uniforms& u = r.lpv().uniforms();
    const uint32_t vpls = r.settings.lpv.rsm_size, k = lpv::rsm_supersample(r.settings.lpv);
    const uint32_t size = vpls * k;  // rendered texels per tile
    ASSERT_EQ(depth.height, size);
    // One tile per distinct view (lpv::assign_rsm_tiles): the atrium is smaller than every
    // cascade, so at k > 1 its four cascades share one.
    ASSERT_EQ(depth.width, size * uint32_t(u.cascade[0].rsm.w));
    if (k > 1) {
        EXPECT_EQ(u.cascade[0].rsm.w, 1.0f);
    }
    const int slots = int(lpv::rsm_vpl_slots(r.settings.lpv));
    const int n = int(r.settings.lpv.grid);
    std::vector<lpv::ShGrid> cpu;
    for (const auto& c : cascades) cpu.emplace_back(n, c.cell_size, c.origin);
    size_t texels = 0, merged = 0, far_sides = 0, full = 0;
    glm::dvec3 texel_flux(0.0), merged_flux(0.0);
    for (uint32_t by = 0; by < vpls; ++by) {
        for (uint32_t bx = 0; bx < vpls * uint32_t(cascades.size()); ++bx) {
            const uint32_t c = bx / vpls;
            std::vector<lpv::RsmTexel> block;
            for (uint32_t j = 0; j < k; ++j) {
                for (uint32_t i = 0; i < k; ++i) {
                    // In the rendered tile that cascade c reads (lpv::assign_rsm_tiles).
                    const uint32_t in_tile = (bx - c * vpls) * k + i, y = by * k + j;
                    const uint32_t x = uint32_t(u.cascade[c].rsm.y) * size + in_tile;
                    const float d = depth.at(x, y)[0];
                    if (d >= 1.0f) continue;
                    const float* nn = normal.at(x, y);
                    const float* f = flux.at(x, y);
                    lpv::RsmTexel t{{rsm_texel_position(u, c, in_tile, y, size, d),
                                     glm::vec3(nn[0], nn[1], nn[2]), glm::vec3(f[0], f[1], f[2])}};
                    if (translucency) {
                        const float* tr = transmitted.at(x, y);
                        t.transmitted = glm::vec3(tr[0], tr[1], tr[2]);
                    }
                    texel_flux += glm::dvec3(t.vpl.flux);
                    texels += t.vpl.flux != glm::vec3(0.0f);
                    block.push_back(t);
                }
            }
            if (k > 1) {
                const size_t lit = size_t(std::count_if(block.begin(), block.end(), [](auto& t) {
                    return t.vpl.flux != glm::vec3(0.0f) || t.transmitted != glm::vec3(0.0f);
                }));
                block = lpv::merge_rsm_block(block, cascades[c].origin, cascades[c].cell_size, n,
                                             slots, -glm::vec3(u.sun_direction));
                full += lit > 0 && block.size() == size_t(slots);
            }
            for (const lpv::RsmTexel& t : block) {
                merged_flux += glm::dvec3(t.vpl.flux);
                if (translucency && t.transmitted != glm::vec3(0.0f)) {
                    const lpv::Vpl far{t.vpl.position, -t.vpl.normal, t.transmitted};
                    lpv::inject_vpls(cpu[c], std::span<const lpv::Vpl>(&far, 1));
                    ++far_sides;
                }
                if (t.vpl.flux == glm::vec3(0.0f)) continue;  // as the shader: nothing to inject
                lpv::inject_vpls(cpu[c], std::span<const lpv::Vpl>(&t.vpl, 1));
                ++merged;
            }
        }
    }
    // The GPU's volumes, cascade by cascade (side by side along X).
    const int count = int(cascades.size());
    double worst = 0, largest = 0;
    for (int ch = 0; ch < 4; ++ch) {
        const std::vector<glm::vec4> gpu = cells(r.readback(kSh[size_t(ch)]));
        for (int c = 0; c < count; ++c) {
            const auto& ref = *cpu[size_t(c)].channels()[size_t(ch)];
            for (int z = 0; z < n; ++z)
                for (int yy = 0; yy < n; ++yy)
                    for (int xx = 0; xx < n; ++xx) {
                        const glm::vec4 g =
                            gpu[size_t(c * n + xx) + size_t(n) * count * (yy + size_t(n) * z)];
                        const glm::vec4 e = ref[size_t(xx + n * (yy + n * z))];
                        for (int q = 0; q < 4; ++q) {
                            const double diff = std::abs(double(g[q]) - e[q]);
                            worst = std::isfinite(diff) ? std::max(worst, diff)
                                                        : std::numeric_limits<double>::infinity();
                            largest = std::max(largest, double(std::abs(e[q])));
                        }
                    }
        }
    }
    std::printf(
        "compute injection vs the CPU reference at %ux supersampling: %zu lit texels merged into "
        "%zu VPLs, %zu far sides, worst difference %.3g of the largest coefficient\n",
        k, texels, merged, far_sides, worst / largest);
    EXPECT_GT(texels, 500u) << "the atrium's sun RSM should hold hundreds of lit texels";
    if (k > 1) {
        // Measured: 11046 lit texels into 2784 VPLs (a block of 16 spans about 4 cells of the
        // atrium's finest cascade).
        EXPECT_LT(merged, texels / 2) << "the merge keeps VPLs apart only by their cells";
    }
    if (supersample == 16) {
        std::printf("%zu blocks used all %d slots\n", full, slots);
        EXPECT_GT(full, 0u) << "no block filled its slots: the last slot's overflow is not tested";
    }
    // The merge moves flux, it does not make or lose it.
    for (int ch = 0; ch < 3; ++ch) {
        EXPECT_NEAR(merged_flux[ch], texel_flux[ch], 1e-5 * texel_flux[ch]) << ch;
    }
    if (translucency) {
        // The sheer curtain covers a few texels of each cascade's 64^2 RSM (measured 8).
        EXPECT_GT(far_sides, 4u) << "the sunlit sheer curtain passes light";
    }
    EXPECT_LT(worst, 1e-5 * largest);
}

INSTANTIATE_TEST_SUITE_P(TranslucencyAndSupersampling, RsmReference,
                         ::testing::Combine(::testing::Bool(), ::testing::Values(1u, 0u, 16u)),
                         [](const ::testing::TestParamInfo<std::tuple<bool, uint32_t>>& p) {
                             const uint32_t k = std::get<1>(p.param);
                             return std::string(std::get<0>(p.param) ? "translucent" : "opaque") +
                                    (k == 1   ? "_rendered"
                                     : k == 0 ? "_merged"
                                              : "_merged_beyond_its_slots");
                         });

// A scene of one quad of `size` x `size` m centred at `centre` with normal `n`, lit from above,
// seen from far away.
scene::Scene quad_scene(glm::vec3 centre, glm::vec3 n, float size) {
    scene::Scene s;
    s.name = "quad";
    n = glm::normalize(n);
    const glm::vec3 t = glm::normalize(
        glm::cross(n, std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0)));
    const glm::vec3 b = glm::cross(n, t);
    for (int k = 0; k < 4; ++k) {
        const float u = (k & 1) ? 0.5f : -0.5f, v = (k & 2) ? 0.5f : -0.5f;
        s.vertices.push_back({centre + size * (u * t + v * b), n, {0, 0}});
    }
    s.indices = {0, 1, 3, 0, 3, 2};
    s.draws.push_back({0, 6, 0, 0});
    s.meshes.push_back({"quad", 1});
    s.materials.push_back({});
    s.lights.push_back({});
    scene::Camera c;
    c.position = centre + glm::vec3(0.3f, 0.2f, 1.0f) * 8.0f;
    c.forward = glm::normalize(centre - c.position);
    c.up = glm::normalize(glm::cross(glm::cross(c.forward, glm::vec3(0, 1, 0)), c.forward));
    s.cameras.push_back(c);
    return s;
}

TEST_F(Injection, VoxelizationCoversTheFacesAQuadCrossesAndNoOthers) {
    // Two cascades of 32^3 cells of 0.125 and 0.25 m over a 2 m quad, both holding it, so that
    // they share one voxelization grid of 1/16 m pixels (lpv::voxel_grids): 2 x 2 samples per
    // face of the first, 4 x 4 of the second. In each, the GV's coverage of the faces of each
    // axis must add up to the quad's area projected onto that axis (each face a cell's area), a
    // face well inside the quad's shadow along its axis be covered fully and no face of an axis
    // the quad is parallel to be covered at all. Where a face is covered, lpv.gv.offset holds
    // where along the axis the quad crosses it (lpv_math.h, face_offset): for the wall facing +X,
    // the same for every face it covers.
    struct Case {
        glm::vec3 n;
        const char* name;
    };
    for (const Case& c : {Case{{1, 0, 0}, "a wall facing +X"},
                          Case{glm::normalize(glm::vec3(1, 0, 1)), "a wall at 45 degrees"}}) {
        const glm::vec3 centre(1.07f, 0.93f, 1.11f);
        const float size = 2.0f;
        const uint32_t n = 32, count = 2;
        const scene::Scene quad = quad_scene(centre, c.n, size);
        samples::Renderer r(context(), quad);
        small_frame(r, lpv::VolumeFormat::Float32);
        r.settings.lpv.cascades = count;
        r.settings.lpv.grid = n;
        r.settings.lpv.cell_size = 0.125f;
        r.render(quad.cameras[0], quad.lights[0], {kGv, "lpv.gv.offset"});
        const std::vector<glm::vec4> gv = cells(r.readback(kGv));
        const std::vector<glm::vec4> offset = cells(r.readback("lpv.gv.offset"));
        ASSERT_EQ(gv.size(), size_t(n) * n * n * count);
        ASSERT_EQ(offset.size(), gv.size());
        const std::vector<lpv::CascadeGrid>& grids = r.lpv().cascades();
        const std::vector<glm::vec4> voxel = lpv::voxel_grids(grids, quad.bounds());
        ASSERT_EQ(voxel[0], voxel[1]) << c.name << ": the cascades should share a grid";
        for (uint32_t k = 0; k < count; ++k) {
            const lpv::CascadeGrid& grid = grids[k];
            const float cell = grid.cell_size;
            const glm::vec3 u = (centre - grid.origin) / cell;
            const float expected_offset = lpv::shared::face_offset(u, 0);
            int offsets_checked = 0, full = 0;
            glm::dvec3 total(0.0);
            for (size_t i = 0; i < gv.size(); ++i) {
                if ((i % (n * count)) / n != k) continue;  // another cascade's texel
                for (int a = 0; a < 3; ++a) {
                    if (gv[i][a] == 0.0f) {
                        EXPECT_EQ(offset[i][a], 0.0f) << c.name << " axis " << a;
                    }
                    EXPECT_GE(offset[i][a], -0.5f);
                    EXPECT_LE(offset[i][a], 0.5f);
                    EXPECT_GE(gv[i][a], 0.0f);
                    EXPECT_LE(gv[i][a], 1.0f);
                    total[a] += gv[i][a];
                }
                full += gv[i].x >= 0.999f;
                if (c.n.z == 0.0f && gv[i].x > 0.0f) {
                    EXPECT_NEAR(offset[i].x, expected_offset, 1e-4f) << c.name << " texel " << i;
                    ++offsets_checked;
                }
            }
            const double faces = double(size / cell);  // along each side of the quad
            const glm::dvec3 expected = glm::dvec3(glm::abs(c.n)) * faces * faces;
            std::printf(
                "%s, cascade %u: coverage per axis %.2f %.2f %.2f (area / s^2 projected: %.2f "
                "%.2f %.2f), %d fully covered X faces, %d offsets at %.3f cells from the face\n",
                c.name, k, total.x, total.y, total.z, expected.x, expected.y, expected.z, full,
                offsets_checked, expected_offset);
            for (int a = 0; a < 3; ++a) {
                // Samples at pixel centres: the pixels along the quad's edges are in or out, up
                // to half its perimeter in pixels (a 45-degree quad: ~4 % of its area, measured
                // 6 % on one axis).
                EXPECT_NEAR(total[a], expected[a], 0.08 * expected[a] + 1.0)
                    << c.name << " cascade " << k << " axis " << a;
            }
            EXPECT_EQ(total.y, 0.0) << c.name;
            if (c.n.z == 0.0f) {
                // The faces the quad covers, less its edges: 14 x 14 of cascade 0's 16 x 16,
                // 6 x 6 of cascade 1's 8 x 8.
                const int inner = int(faces) - 2;
                EXPECT_GE(full, inner * inner) << c.name << " cascade " << k;
                EXPECT_GT(offsets_checked, inner * inner) << c.name << " cascade " << k;
            }
        }
    }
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
    r.settings.lpv.atomics = lpv::Atomics::FixedPoint;
    const Frame fixed = render(r, cornell, "compute-scatter");
    const double sh = relative_error(fixed.sh, floats.sh, 4);
    const double accum = relative_error(fixed.accum, floats.accum, 4);
    std::printf("fixed point vs float atomics: injected %.3g, accumulated %.3g (relative)\n", sh,
                accum);
    EXPECT_LT(sh, 1e-4);
    EXPECT_LT(accum, 1e-3);
    // The voxelization's fixed point: 2^-16 per fragment's share of a face.
    EXPECT_LT(relative_error(&fixed.gv, &floats.gv, 1), 1e-4);
}

TEST_F(Injection, GraphicsVariantsLightTheCornellBoxLikeCompute) {
    // The whole graphics GI (injection + propagation) against the compute one, on the frame.
    const scene::Scene cornell = scene::cornell_box();
    samples::Renderer r(context(), cornell);
    small_frame(r, lpv::VolumeFormat::Float32);
    const Frame compute = render(r, cornell, "compute-gather");
    for (const std::string variant : {"graphics-gather", "graphics-scatter"}) {
        const Frame graphics = render(r, cornell, variant);
        const double error = relative_error(graphics.accum, compute.accum, 4);
        // The floors' volumes too: their injection leaves out the VPLs facing up in both.
        const double floor = relative_error(graphics.floor, compute.floor, 4);
        std::printf(
            "%s vs compute-gather, %u propagations: accumulation relative error %.3g, the "
            "floors' %.3g\n",
            variant.c_str(), r.settings.lpv.propagations, error, floor);
        EXPECT_LT(error, 1e-4) << variant;
        EXPECT_LT(floor, 1e-4) << variant;
    }
}

TEST_F(Injection, TheFloorsVolumesHoldTheLightOfEveryEmitterButThoseFacingUp) {
    // Settings::floor_volumes: in the Cornell box, whose sunlit floor patch is most of its
    // VPLs' flux, the floors' volumes hold no light of an emitter facing up: every cell's mask
    // (sum of flux x normal, flux) has its y at most half its flux (lpv_math.h, faces_up), where
    // the whole light's floor cells have nearly all of it up; and they hold the walls' light.
    const scene::Scene cornell = scene::cornell_box();
    samples::Renderer r(context(), cornell);
    small_frame(r, lpv::VolumeFormat::Float32);
    const Frame f = render(r, cornell);
    double all = 0.0, floor = 0.0, up_cells = 0.0;
    for (size_t i = 0; i < f.accum[3].size(); ++i) {
        const glm::vec4 m = f.accum[3][i], fm = f.floor[3][i];
        all += m.w;
        floor += fm.w;
        EXPECT_LE(fm.y, 0.5f * fm.w + 1e-6f) << "cell " << i;
        up_cells += m.y > 0.9f * m.w && m.w > 0.0f;
    }
    std::printf(
        "the floors' volumes hold %.3f of the whole light's flux; %.0f cells of it face up\n",
        floor / all, up_cells);
    EXPECT_GT(up_cells, 100.0);
    EXPECT_GT(floor, 0.01 * all);
    EXPECT_LT(floor, 0.9 * all);
    // Off, none are built.
    r.settings.lpv.floor_volumes = false;
    r.render(cornell.cameras[0], cornell.lights[0]);
    for (const auto& t : r.timings()) EXPECT_EQ(t.name.find("floor"), std::string::npos) << t.name;
}

// Cascade c of a volume of `count` cascades side by side along X, as one n^3 cascade.
std::vector<glm::vec4> cascade_of(const std::vector<glm::vec4>& all, int n, int count, int c) {
    std::vector<glm::vec4> out(size_t(n) * size_t(n) * size_t(n));
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                out[size_t(x + n * (y + n * z))] =
                    all[size_t(c * n + x) + size_t(n) * size_t(count) * size_t(y + n * z)];
    return out;
}

// A propagator and a grid size.
class PropagationBox : public GpuTest,
                       public ::testing::WithParamInterface<std::tuple<std::string, uint32_t>> {};

TEST_P(PropagationBox, LightStaysWithinACellOfTheScenesBoundsAsInTheCpuReference) {
    // The atrium is smaller than each of its cascades: light propagates only in the cells within
    // a cell of its bounds (lpv::propagation_box). Each variant's accumulated light must be the
    // CPU reference's, propagated from the frame's own injected light and GV in that box, and
    // nothing beyond it, though light reaches the box's edge (so the test is not vacuous). At
    // 20^3 the cascades' tiles start at the boxes' corners (lpv/tiles.glsl) and their last ones
    // reach past the cascades' edges.
    const auto [propagator, grid] = GetParam();
    const scene::Scene atrium = scene::atrium();
    samples::Renderer r(context(), atrium);
    small_frame(r, lpv::VolumeFormat::Float32);
    r.settings.lpv.grid = grid;
    r.settings.lpv.propagations = 4;  // enough to reach past the box's one-cell margin
    r.settings.lpv.propagator = lpv::parse_propagator(propagator);
    const Frame f = render(r, atrium);
    const auto& cascades = r.lpv().cascades();
    const lpv::Uniforms& u = r.lpv().uniforms();
    const int n = int(r.settings.lpv.grid), count = int(cascades.size());
    size_t boxed = 0;
    for (int c = 0; c < count; ++c) {
        const lpv::PropagationBox box = lpv::propagation_box(cascades[size_t(c)], atrium.bounds());
        EXPECT_EQ(glm::ivec3(u.cascade[c].box_min), box.first) << c;
        EXPECT_EQ(glm::ivec3(u.cascade[c].box_max), box.last) << c;
        boxed += glm::any(glm::greaterThan(box.first, glm::ivec3(0))) ||
                 glm::any(glm::lessThan(box.last, glm::ivec3(n - 1)));
        lpv::ShGrid injected(n, cascades[size_t(c)].cell_size, cascades[size_t(c)].origin);
        lpv::ShGrid gpu = injected;
        lpv::GvGrid gv(n, injected.cell_size, injected.origin);
        gv.coverage = cascade_of(f.gv, n, count, c);
        for (int ch = 0; ch < 4; ++ch) {
            *injected.channels()[size_t(ch)] = cascade_of(f.sh[ch], n, count, c);
            *gpu.channels()[size_t(ch)] = cascade_of(f.accum[ch], n, count, c);
        }
        injected.box_min = box.first;
        injected.box_max = box.last;
        const lpv::ShGrid cpu = lpv::propagate(injected, gv, 4, true);
        const double error = coefficient_error(gpu, cpu, 1e-6 * largest_coefficient(cpu), 1e-4);
        std::printf("%s, cascade %d: box (%d %d %d)..(%d %d %d) of %d^3, error %.3g\n",
                    propagator.c_str(), c, box.first.x, box.first.y, box.first.z, box.last.x,
                    box.last.y, box.last.z, n, error);
        EXPECT_LE(error, 1.0) << propagator << " cascade " << c;
        // Light in the box's outer cells, none beyond them.
        size_t edge = 0, beyond = 0;
        for (int z = 0; z < n; ++z)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const glm::ivec3 cell(x, y, z);
                    const bool lit = gpu.r[gpu.index(cell)] != glm::vec4(0.0f);
                    if (!injected.propagates(cell)) {
                        beyond += lit;
                    } else if (glm::any(glm::equal(cell, box.first)) ||
                               glm::any(glm::equal(cell, box.last))) {
                        edge += lit;
                    }
                }
        EXPECT_EQ(beyond, 0u) << propagator << " cascade " << c;
        EXPECT_GT(edge, 0u) << propagator << " cascade " << c
                            << ": no light reached the box's edge";
    }
    EXPECT_EQ(boxed, size_t(count)) << "every cascade holds the atrium with cells to spare";
}

INSTANTIATE_TEST_SUITE_P(
    Variants, PropagationBox,
    ::testing::Combine(::testing::Values("compute-gather", "compute-scatter",
                                         "compute-scatter-slots", "graphics-gather",
                                         "graphics-scatter"),
                       ::testing::Values(32u, 20u)),
    [](const ::testing::TestParamInfo<std::tuple<std::string, uint32_t>>& param) {
        std::string name =
            std::get<0>(param.param) + "_" + std::to_string(std::get<1>(param.param));
        std::replace(name.begin(), name.end(), '-', '_');
        return name;
    });

// How many VPLs land in each cell of the volumes (width n x cascades, the cascades side by
// side along X), the VPL images decoded as the injection decodes them (lpv/inject_point.glsl:
// the depth at the block's centre moved by the offset in the alphas, through the cascade's
// inverse light view; the cell of p + s/2 n).
std::vector<size_t> vpls_per_cell(samples::Renderer& r) {
    const img::Image flux = r.layer("lpv.rsm.vpl.flux"), normal = r.layer("lpv.rsm.vpl.normal"),
                     depth = r.layer("lpv.rsm.vpl.depth");
    const auto& cascades = r.lpv().cascades();
    const lpv::Uniforms& u = r.lpv().uniforms();
    const uint32_t rsm = r.settings.lpv.rsm_size;
    const int n = int(r.settings.lpv.grid), width = n * int(cascades.size());
    std::vector<size_t> count(size_t(width) * size_t(n) * size_t(n), 0);
    for (uint32_t y = 0; y < depth.height; ++y) {
        for (uint32_t x = 0; x < depth.width; ++x) {
            const float d = depth.at(x, y)[0];
            if (d >= 1.0f) continue;
            const uint32_t c = x / rsm;
            const float* f = flux.at(x, y);
            const float* nn = normal.at(x, y);
            const float s = cascades[c].cell_size;
            const glm::vec3 q = lpv::shared::vpl_target(
                rsm_texel_position(u, c, x - c * rsm, y, rsm, d, glm::vec2(f[3], nn[3])),
                glm::vec3(nn[0], nn[1], nn[2]), s);
            const glm::ivec3 cell(glm::floor((q - cascades[c].origin) / s));
            if (glm::any(glm::lessThan(cell, glm::ivec3(0))) ||
                glm::any(glm::greaterThanEqual(cell, glm::ivec3(n)))) {
                continue;  // outside the grid: the injection drops it
            }
            ++count[size_t(int(c) * n + cell.x) + size_t(width) * size_t(cell.y + n * cell.z)];
        }
    }
    return count;
}

TEST_F(Injection, HalfFloatVolumesAreBlendedWithinHalfPrecision) {
    // f16 volumes (the default): every blended add rounds to f16 (10 stored bits; lavapipe's
    // blending rounds toward zero, so an add may lose up to 2^-10 of the running sum), where the
    // compute injection sums in f32 buffers and rounds once. So in a cell where N VPLs land the
    // graphics path may differ by (N + 1) 2^-10 of the running sums, which the cell's DC term
    // bounds (a cosine lobe's band-1 terms are at most 2/sqrt(3) of its DC term; the mask's
    // normal sum at most its flux): checked cell by cell, so that the many VPLs in the coarse
    // cascades' cells (the RSM is fitted to the built-in box, smaller than every cascade) do not
    // loosen the bound of the few in the finest cascade's.
    const scene::Scene cornell = scene::cornell_box();
    samples::Renderer r(context(), cornell);
    small_frame(r, lpv::VolumeFormat::Float16);
    std::vector<std::string> capture = kSh;
    for (const char* layer : {"lpv.rsm.vpl.flux", "lpv.rsm.vpl.normal", "lpv.rsm.vpl.depth"})
        capture.push_back(layer);
    std::vector<size_t> count;
    auto half_frame = [&](const std::string& variant) {
        lpv::apply_variant(r.settings.lpv, variant);
        r.render(cornell.cameras[0], cornell.lights[0], capture);
        count = vpls_per_cell(r);
        Frame f;
        auto read = [&](const std::string& layer) {
            const auto& rb = r.readback(layer);
            std::vector<glm::vec4> out(rb.size() / 8);
            const auto* bits = static_cast<const uint16_t*>(rb.data());
            for (size_t i = 0; i < out.size(); ++i)
                for (int k = 0; k < 4; ++k) out[i][k] = img::half_to_float(bits[i * 4 + k]);
            return out;
        };
        for (int c = 0; c < 4; ++c) f.sh[c] = read(kSh[c]);
        return f;
    };
    const Frame compute = half_frame("compute-gather");
    const Frame graphics = half_frame("graphics-scatter");
    ASSERT_EQ(count.size(), compute.sh[0].size());
    double worst = 0;  // the largest difference as a fraction of its cell's bound
    size_t lit = 0, most = 0;
    for (size_t i = 0; i < count.size(); ++i) {
        most = std::max(most, count[i]);
        for (int ch = 0; ch < 4; ++ch) {
            const glm::vec4 a = graphics.sh[ch][i], b = compute.sh[ch][i];
            const float scale = ch < 3 ? 1.1547f * std::abs(b.x) : std::abs(b.w);
            const double bound = (double(count[i]) + 1.0) * std::ldexp(1.0, -10) * scale +
                                 std::ldexp(1.0, -24);  // f16's smallest step
            lit += ch == 0 && b.x != 0.0f;
            for (int k = 0; k < 4; ++k) {
                const double diff = std::abs(double(a[k]) - double(b[k]));
                // Fails on a NaN, which a comparison would pass.
                if (!(diff <= bound)) {
                    ADD_FAILURE() << "cell " << i << " channel " << ch << " coefficient " << k
                                  << ": graphics " << a[k] << ", compute " << b[k] << ", "
                                  << count[i] << " VPLs";
                    return;
                }
                worst = std::max(worst, diff / bound);
            }
        }
    }
    std::printf(
        "f16 injection graphics vs compute: SH and mask relative error %.3g; up to %zu "
        "VPLs in a cell, the largest difference %.2f of its cell's bound\n",
        relative_error(graphics.sh, compute.sh, 4), most, worst);
    EXPECT_GT(lit, 50u) << "the box's light is injected (81 cells measured)";
}

}  // namespace
}  // namespace eng::test
