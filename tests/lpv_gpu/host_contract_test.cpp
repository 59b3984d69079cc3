// The GI module's contract with a host (issue 9): frames captured by value, two instances in one
// graph and registry, injection and propagator chosen on their own, the host's own geometry, the
// G-buffer contract (named mismatches, reversed-Z) and requirements without geometry shaders.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <glm/gtc/matrix_transform.hpp>
#include <map>

#include "direct/direct_lighting.hpp"
#include "engine/graph/executor.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/graph/readback.hpp"
#include "engine/scene/builtin.hpp"
#include "engine/vk/transfer.hpp"
#include "gpu_fixture.hpp"
#include "lpv/lpv_module.hpp"

namespace eng::test {
namespace {

constexpr VkExtent2D kSize{128, 96};

// sum |a - b| / sum |b| over RGB; infinite on a NaN or a shape mismatch.
double relative_difference(const img::Image& a, const img::Image& b) {
    if (a.width != b.width || a.height != b.height) return INFINITY;
    double diff = 0, total = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        if (i % 4 == 3) continue;
        if (!std::isfinite(a.pixels[i]) || !std::isfinite(b.pixels[i])) return INFINITY;
        diff += std::abs(double(a.pixels[i]) - b.pixels[i]);
        total += std::abs(double(b.pixels[i]));
    }
    return total > 0 ? diff / total : INFINITY;
}

double mean_rgb(const img::Image& a) {
    double sum = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        if (i % 4 != 3) sum += a.pixels[i];
    }
    return sum / double(a.pixels.size());
}

scene::CameraMatrices view(const scene::Scene& s, glm::vec3 shift = glm::vec3(0.0f)) {
    scene::Camera c = s.cameras.at(0);
    c.position += shift;
    return scene::camera_matrices(c, float(kSize.width) / float(kSize.height));
}

// The direct module's G-buffer and one or more GI instances, in graphs the test builds itself as a
// host would: nothing is recorded until run().
class HostContract : public GpuTest {
protected:
    void SetUp() override {
        GpuTest::SetUp();
        cornell_ = scene::cornell_box();
        gpu_scene_ = std::make_unique<scene::GpuScene>(context(), cornell_);
        direct_ = &registry_.add<direct::DirectLightingModule>(context());
        gi_ = &registry_.add<lpv::LpvModule>(context());
        gi_->settings.format = lpv::VolumeFormat::Float32;
    }

    lpv::FrameInputs inputs(const scene::CameraMatrices& camera) const {
        lpv::FrameInputs in;
        in.scene = gpu_scene_.get();
        in.camera = camera;
        in.sun = cornell_.lights.at(0);
        in.resolution = kSize;
        return in;
    }

    // The G-buffer for `camera` into a new graph.
    std::unique_ptr<rg::RenderGraph> graph_with_gbuffer(const scene::CameraMatrices& camera) {
        auto graph = std::make_unique<rg::RenderGraph>();
        direct_->set_frame({gpu_scene_.get(), camera, cornell_.lights.at(0), kSize});
        registry_.build_node(*graph, "direct.gbuffer");
        return graph;
    }

    std::unique_ptr<rg::ImageReadback> read(rg::RenderGraph& graph, const std::string& name) {
        const rg::ImageHandle h = graph.blackboard().image(name);
        auto rb =
            std::make_unique<rg::ImageReadback>(context(), graph.resource(h.index).image, name);
        rb->add_to(graph, h);
        return rb;
    }

    void run(rg::RenderGraph& graph) {
        rg::GraphExecutor executor(context(), pipelines());
        executor.run(graph.compile());
        executor.wait_idle();
    }

    // One view, the default instance through add(): the indirect layer.
    // `rebuild`: build the volumes even where the last frame's could be reused.
    img::Image indirect(const scene::CameraMatrices& camera, bool rebuild = false) {
        lpv::FrameInputs in = inputs(camera);
        in.rebuild = rebuild;
        return indirect_of(*graph_with_gbuffer(camera), in);
    }

    // The default instance added to `graph` with `in`, run: the indirect layer.
    img::Image indirect_of(rg::RenderGraph& graph, const lpv::FrameInputs& in) {
        gi_->add(graph, in);
        auto rb = read(graph, eng::frame::kIndirect);
        run(graph);
        return rb->image();
    }

    scene::Scene cornell_;
    std::unique_ptr<scene::GpuScene> gpu_scene_;
    mod::Registry registry_{&context()};
    direct::DirectLightingModule* direct_ = nullptr;
    lpv::LpvModule* gi_ = nullptr;
};

TEST_F(HostContract, TwoViewsBuiltBeforeEitherIsRecordedEachRenderTheirOwn) {
    const scene::CameraMatrices a = view(cornell_),
                                b = view(cornell_, glm::vec3(0.35f, 0.2f, 0.4f));
    const img::Image a_alone = indirect(a);
    const img::Image b_alone = indirect(b);
    ASSERT_GT(mean_rgb(a_alone), 0.0);
    const double views_differ = relative_difference(b_alone, a_alone);
    EXPECT_GT(views_differ, 0.05) << "the two views must differ for this test to mean anything";

    // Both graphs set up (registry route: set_frame, then the stage) before either is recorded.
    auto graph_a = graph_with_gbuffer(a);
    gi_->set_frame(inputs(a));
    registry_.build(*graph_a, "gi", "compute-gather");
    auto graph_b = graph_with_gbuffer(b);
    gi_->set_frame(inputs(b));
    registry_.build(*graph_b, "gi", "compute-gather");
    auto rb_a = read(*graph_a, eng::frame::kIndirect);
    auto rb_b = read(*graph_b, eng::frame::kIndirect);
    run(*graph_a);
    run(*graph_b);
    const double a_error = relative_difference(rb_a->image(), a_alone);
    const double b_error = relative_difference(rb_b->image(), b_alone);
    std::printf("views differ by %.3f; in flight together: A %.2g, B %.2g off\n", views_differ,
                a_error, b_error);
    EXPECT_LT(a_error, 1e-6);
    EXPECT_LT(b_error, 1e-6);
}

TEST_F(HostContract, TwoInstancesShareOneGraphAndOneRegistry) {
    lpv::Instance second;
    second.name = "lpv.coarse";
    second.stage = "gi.coarse";
    second.bindings.indirect = "lighting.indirect.coarse";
    auto& coarse = registry_.add<lpv::LpvModule>(context(), second);
    coarse.settings.format = lpv::VolumeFormat::Float32;
    coarse.settings.propagations = 4;
    coarse.settings.rsm_size = 32;
    const scene::CameraMatrices camera = view(cornell_);

    // Each alone.
    const img::Image fine_alone = indirect(camera);
    img::Image coarse_alone;
    {
        auto graph = graph_with_gbuffer(camera);
        coarse.add(*graph, inputs(camera));
        auto rb = read(*graph, second.bindings.indirect);
        run(*graph);
        coarse_alone = rb->image();
    }
    // Both in one graph, through the one registry's stages.
    auto graph = graph_with_gbuffer(camera);
    gi_->set_frame(inputs(camera));
    registry_.build(*graph, "gi", "compute-gather");
    coarse.set_frame(inputs(camera));
    registry_.build(*graph, "gi.coarse", "compute-scatter");
    auto rb_fine = read(*graph, eng::frame::kIndirect);
    auto rb_coarse = read(*graph, second.bindings.indirect);
    run(*graph);
    EXPECT_LT(relative_difference(rb_fine->image(), fine_alone), 1e-6);
    // compute-scatter against compute-gather alone: the same light to float precision.
    EXPECT_LT(relative_difference(rb_coarse->image(), coarse_alone), 1e-4);
    EXPECT_GT(relative_difference(coarse_alone, fine_alone), 0.01) << "the settings must matter";
    // Their nodes and resources are apart by name.
    EXPECT_NO_THROW(registry_.node("lpv.coarse.propagate.compute-gather"));
    EXPECT_TRUE(graph->blackboard().has("lpv.coarse.accum.r"));
    EXPECT_TRUE(graph->blackboard().has("lpv.accum.r"));
}

TEST_F(HostContract, AnInjectionFeedsAnyPropagator) {
    // Graphics injection into compute propagators and compute injection into graphics ones light
    // the box like the paper's pairings (which the CPU reference checks elsewhere).
    const scene::CameraMatrices camera = view(cornell_);
    gi_->settings.cascades = 2;  // ten frames: keep each small
    gi_->settings.grid = 16;
    std::map<std::string, img::Image> images;
    for (lpv::Injection i : lpv::all_injections()) {
        for (lpv::Propagator p : lpv::all_propagators()) {
            gi_->settings.injection = i;
            gi_->settings.propagator = p;
            images[lpv::variant_name(gi_->settings)] = indirect(camera);
        }
    }
    const img::Image& reference = images.at("compute-gather");
    ASSERT_GT(mean_rgb(reference), 0.0);
    for (const auto& [name, image] : images) {
        const double d = relative_difference(image, reference);
        std::printf("%-45s %.2g off compute-gather\n", name.c_str(), d);
        EXPECT_LT(d, 1e-4) << name;
    }
}

// The Cornell box as a host would hold it: its own vertex layout (normal first, position at
// byte 16 of a 32-byte vertex, no uvs), 16-bit indices, model-space positions and a model matrix
// per draw.
struct HostMesh {
    vk::Buffer vertices, indices;
    glm::mat4 model{1.0f};
};

HostMesh host_mesh(vk::Context& context, const scene::Scene& s) {
    struct Vertex {
        glm::vec3 normal;
        float pad0;
        glm::vec3 position;
        float pad1;
    };
    static_assert(sizeof(Vertex) == 32);
    HostMesh m;
    m.model = glm::translate(glm::mat4(1.0f), glm::vec3(0.5f, -1.0f, 2.0f)) *
              glm::rotate(glm::mat4(1.0f), 0.5f, glm::vec3(0, 1, 0)) *
              glm::scale(glm::mat4(1.0f), glm::vec3(2.0f));
    const glm::mat4 to_model = glm::inverse(m.model);
    const glm::mat3 normal_to_model = glm::transpose(glm::mat3(m.model));
    std::vector<Vertex> v;
    for (const scene::Vertex& w : s.vertices) {
        v.push_back({glm::normalize(normal_to_model * w.normal), 0.0f,
                     glm::vec3(to_model * glm::vec4(w.position, 1.0f)), 0.0f});
    }
    EXPECT_LT(s.vertices.size(), 65536u);
    std::vector<uint16_t> idx(s.indices.begin(), s.indices.end());
    m.vertices =
        vk::Buffer(context, {v.size() * sizeof(Vertex),
                             VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             vk::MemoryUsage::GpuOnly, "host vertices"});
    vk::upload_buffer(context, m.vertices, vk::as_bytes(v));
    m.indices =
        vk::Buffer(context, {idx.size() * sizeof(uint16_t),
                             VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             vk::MemoryUsage::GpuOnly, "host indices"});
    vk::upload_buffer(context, m.indices, vk::as_bytes(idx));
    return m;
}

TEST_F(HostContract, TheHostsOwnGeometryLightsLikeTheEnginesScene) {
    const HostMesh mesh = host_mesh(context(), cornell_);
    frame::Geometry geometry;
    geometry.bounds = cornell_.bounds();
    geometry.robust_bounds = lpv::robust_bounds(cornell_);
    std::vector<std::string> passes;
    geometry.draw = [&](frame::GeometryPass& pass) {
        passes.push_back(pass.name());
        for (const scene::Draw& d : cornell_.draws) {
            frame::MeshDraw draw;
            draw.mesh.vertex_buffer = mesh.vertices.handle();
            draw.mesh.stride = 32;
            draw.mesh.position_offset = 16;
            draw.mesh.normal_offset = 0;
            draw.mesh.index_buffer = mesh.indices.handle();
            draw.mesh.index_type = VK_INDEX_TYPE_UINT16;
            draw.mesh.first_index = d.first_index;
            draw.mesh.index_count = d.index_count;
            draw.model = mesh.model;
            draw.base_color = cornell_.materials.at(d.material).base_color;
            pass.draw(draw);
        }
    };
    const scene::CameraMatrices camera = view(cornell_);
    const img::Image engine_scene = indirect(camera);
    auto graph = graph_with_gbuffer(camera);
    lpv::FrameInputs in = inputs(camera);
    in.scene = nullptr;
    in.geometry = geometry;
    gi_->add(*graph, in);
    auto rb = read(*graph, eng::frame::kIndirect);
    run(*graph);
    const double d = relative_difference(rb->image(), engine_scene);
    std::printf("host geometry vs the engine's scene: %.2g\n", d);
    EXPECT_LT(d, 2e-3);
    EXPECT_EQ(passes, (std::vector<std::string>{"lpv.rsm", "lpv.voxelize"}));
}

TEST_F(HostContract, AnEngineSceneUploadedThroughTheHostsBatchSubmitsNothingItself) {
    const uint64_t before = context().immediate_submissions();
    vk::UploadBatch uploads(context());
    scene::GpuScene batched(context(), cornell_, &uploads);
    EXPECT_EQ(context().immediate_submissions(), before);
    EXPECT_GT(uploads.pending(), 2u);  // vertices, indices, the white texture
    // The host records them into its command buffer; here one of the context's, then the frame.
    context().immediate([&](VkCommandBuffer cmd) { uploads.record(cmd); });
    uploads.release();
    const scene::CameraMatrices camera = view(cornell_);
    const img::Image reference = indirect(camera);
    auto graph = graph_with_gbuffer(camera);
    lpv::FrameInputs in = inputs(camera);
    in.scene = &batched;
    gi_->add(*graph, in);
    auto rb = read(*graph, eng::frame::kIndirect);
    run(*graph);
    EXPECT_LT(relative_difference(rb->image(), reference), 1e-6);
}

bool bit_identical(const img::Image& a, const img::Image& b) {
    return a.width == b.width && a.height == b.height &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

TEST_F(HostContract, ACameraOnlyFrameReusesTheVolumesAndIsBitIdenticalToARebuiltOne) {
    // Fixed-point atomics: a rebuild adds in whatever order, and integer adds do not care.
    gi_->settings.atomics = lpv::Atomics::FixedPoint;
    const scene::CameraMatrices camera = view(cornell_);
    const img::Image first = indirect(camera);
    EXPECT_FALSE(gi_->last_frame_reused());
    // The camera moves by a hundredth of the finest cell: the cascades stay where they were.
    const float cell = gi_->cascades().at(0).cell_size;
    const scene::CameraMatrices moved = view(cornell_, glm::vec3(0.01f * cell, 0.0f, 0.0f));
    const img::Image reused = indirect(moved);
    EXPECT_TRUE(gi_->last_frame_reused());
    // The same frame rebuilt.
    const img::Image rebuilt = indirect(moved, true);
    EXPECT_FALSE(gi_->last_frame_reused());
    EXPECT_TRUE(bit_identical(reused, rebuilt));
    EXPECT_GT(relative_difference(reused, first), 0.0) << "the camera moved: the pixels differ";
    EXPECT_GT(mean_rgb(reused), 0.0);
}

TEST_F(HostContract, CascadesThatDidNotMoveKeepTheirVolumesInEveryPropagatorWithTheExtensions) {
    // Fixed-point atomics: a rebuild adds in whatever order, and integer adds do not care.
    gi_->settings.atomics = lpv::Atomics::FixedPoint;
    gi_->settings.propagations = 4;
    const scene::CameraMatrices camera = view(cornell_);
    // The indirect layer and the bytes of the four accumulated volumes (every cascade: the
    // Cornell box's view reads only some of them).
    struct Result {
        img::Image indirect;
        std::vector<uint8_t> volumes;
    };
    const auto frame = [&](const lpv::FrameInputs& in) {
        auto graph = graph_with_gbuffer(in.camera);
        gi_->add(*graph, in);
        auto indirect = read(*graph, eng::frame::kIndirect);
        std::vector<std::unique_ptr<rg::ImageReadback>> volumes;
        for (const std::string& name : gi_->names().accum) volumes.push_back(read(*graph, name));
        if (gi_->settings.sky_light) volumes.push_back(read(*graph, gi_->names().sky));
        if (gi_->settings.fog > 0.0f) volumes.push_back(read(*graph, gi_->names().fog_source));
        if (gi_->settings.glossy) volumes.push_back(read(*graph, gi_->names().gv));
        if (gi_->settings.bounces > 1) {
            for (const std::string& name : gi_->names().bounces) {
                volumes.push_back(read(*graph, name));
            }
        }
        run(*graph);
        Result r{indirect->image(), {}};
        for (const auto& v : volumes) {
            const auto* bytes = static_cast<const uint8_t*>(v->data());
            r.volumes.insert(r.volumes.end(), bytes, bytes + v->size());
        }
        return r;
    };
    // Every propagator, and the default one with the sky light, the fog, the glossy reflections
    // and two bounces, whose volumes (the sky's, the fog's source, the geometry volume) are
    // kept too.
    std::vector<std::pair<lpv::Propagator, bool>> runs;
    for (lpv::Propagator p : lpv::all_propagators()) runs.push_back({p, false});
    runs.push_back({lpv::Propagator::ComputeGather, true});
    for (const auto& [p, sky] : runs) {
        SCOPED_TRACE(std::string(lpv::to_string(p)) + (sky ? " with the extensions" : ""));
        gi_->settings.propagator = p;
        gi_->settings.sky_light = sky;
        gi_->settings.fog = sky ? 0.05f : 0.0f;
        gi_->settings.glossy = sky;
        gi_->settings.bounces = sky ? 2 : 1;
        lpv::FrameInputs in = inputs(camera);
        in.sky_radiance = glm::vec3(0.5f);
        const Result first = frame(in);
        ASSERT_EQ(gi_->last_frame_built().size(), 4u) << "a new propagator builds every cascade";
        // Cascades 0 and 2 moved by a cell, 1 and 3 stayed.
        in.cascades = gi_->cascades();
        in.cascades[0].origin.x += in.cascades[0].cell_size;
        in.cascades[2].origin.y -= in.cascades[2].cell_size;
        const Result partial = frame(in);
        EXPECT_EQ(gi_->last_frame_built(), (std::vector<uint32_t>{0, 2}));
        EXPECT_FALSE(gi_->last_frame_reused());
        in.rebuild = true;
        const Result rebuilt = frame(in);
        EXPECT_EQ(gi_->last_frame_built().size(), 4u);
        EXPECT_TRUE(partial.volumes == rebuilt.volumes) << "kept cascades differ from a rebuild";
        EXPECT_TRUE(bit_identical(partial.indirect, rebuilt.indirect));
        EXPECT_FALSE(partial.volumes == first.volumes) << "the moved cascades must change";
        EXPECT_GT(mean_rgb(partial.indirect), 0.0);
        in.rebuild = false;
        frame(in);
        EXPECT_TRUE(gi_->last_frame_reused()) << "nothing moved since";
        if (sky) {
            in.sky_radiance = glm::vec3(1.0f, 0.5f, 0.25f);
            const Result other_sky = frame(in);
            EXPECT_TRUE(gi_->last_frame_reused()) << "the sky's radiance is the resolve's";
            EXPECT_FALSE(bit_identical(other_sky.indirect, partial.indirect));
        }
    }
    // Emitters: a partial build injects each built cascade's own points (their ranges
    // renumbered with the cascades), in both injections.
    gi_->settings.sky_light = gi_->settings.glossy = false;
    gi_->settings.fog = 0.0f;
    gi_->settings.bounces = 1;
    gi_->settings.propagator = lpv::Propagator::ComputeGather;
    const scene::Bounds b = cornell_.bounds();
    const glm::vec3 c(b.center().x, b.max.y - 0.05f * b.size().y, b.center().z);
    auto lamp = std::make_shared<lpv::Emitters>();
    lamp->triangles.push_back({{c + glm::vec3(-0.2f, 0, -0.2f), c + glm::vec3(0.2f, 0, -0.2f),
                                c + glm::vec3(0.2f, 0, 0.2f)},
                               glm::vec3(0, -1, 0),
                               glm::vec3(5.0f)});
    lamp->version = 1;
    for (const lpv::Injection injection : lpv::all_injections()) {
        SCOPED_TRACE(std::string("emitters, ") + lpv::to_string(injection));
        gi_->settings.injection = injection;
        lpv::FrameInputs in = inputs(camera);
        in.emitters = lamp;
        const Result first = frame(in);
        ASSERT_GT(gi_->emitter_points(3).size(), 0u);
        in.cascades = gi_->cascades();
        in.cascades[1].origin.z += in.cascades[1].cell_size;
        in.cascades[3].origin.x -= in.cascades[3].cell_size;
        const Result partial = frame(in);
        EXPECT_EQ(gi_->last_frame_built(), (std::vector<uint32_t>{1, 3}));
        in.rebuild = true;
        const Result rebuilt = frame(in);
        EXPECT_TRUE(partial.volumes == rebuilt.volumes) << "kept cascades differ from a rebuild";
        EXPECT_TRUE(bit_identical(partial.indirect, rebuilt.indirect));
        EXPECT_FALSE(partial.volumes == first.volumes) << "the moved cascades must change";
    }
    // The cascades that hold the whole box share one voxelization grid at the finest of their
    // cells (lpv::voxel_grids) and one sky view (lpv::sky_uniforms). Cascade 0 moved off the
    // box leaves that grid to cascade 1's cells: the three that did not move are rebuilt on it
    // too, as a rebuild would, their sky light with them.
    gi_->settings.injection = lpv::Injection::Compute;
    gi_->settings.sky_light = true;
    lpv::FrameInputs in = inputs(camera);
    in.sky_radiance = glm::vec3(0.5f);
    frame(in);
    ASSERT_EQ(lpv::voxel_grids(gi_->cascades(), b)[0], lpv::voxel_grids(gi_->cascades(), b)[3])
        << "every cascade should hold the Cornell box";
    in.cascades = gi_->cascades();
    in.cascades[0].origin.x += 0.75f * in.cascades[0].extent().x;
    const Result partial = frame(in);
    EXPECT_EQ(gi_->last_frame_built(), (std::vector<uint32_t>{0, 1, 2, 3}));
    in.rebuild = true;
    const Result rebuilt = frame(in);
    EXPECT_TRUE(partial.volumes == rebuilt.volumes);
    EXPECT_TRUE(bit_identical(partial.indirect, rebuilt.indirect));
    // Moved back by a cell short of where it was, it holds the box again: all four share again.
    in.rebuild = false;
    in.cascades[0].origin.x -= 0.75f * in.cascades[0].extent().x - in.cascades[0].cell_size;
    frame(in);
    const std::vector<glm::vec4> grids = lpv::voxel_grids(gi_->cascades(), b);
    EXPECT_EQ(grids[0], grids[3]) << "cascade 0 should hold the box again";
    EXPECT_EQ(gi_->last_frame_built(), (std::vector<uint32_t>{0, 1, 2, 3}));
}

TEST_F(HostContract, AFrameThatChangesOnlyResolveSettingsReusesTheVolumesAndMatchesARebuild) {
    gi_->settings.atomics = lpv::Atomics::FixedPoint;  // rebuilds bit-identical (see above)
    const scene::CameraMatrices camera = view(cornell_);
    const img::Image first = indirect(camera);
    gi_->settings.intensity = 2.0f;
    gi_->settings.damping = true;
    gi_->settings.resolve = lpv::Resolve::Full;
    const img::Image reused = indirect(camera);
    EXPECT_TRUE(gi_->last_frame_reused());
    EXPECT_TRUE(bit_identical(reused, indirect(camera, true)));
    EXPECT_GT(mean_rgb(reused), 1.5 * mean_rgb(first)) << "twice the intensity, a little damped";
}

TEST_F(HostContract, TheVolumesAreRebuiltWhenTheSunTheSettingsTheCascadesOrTheGeometryChange) {
    const scene::CameraMatrices camera = view(cornell_);
    const auto frame = [&](const lpv::FrameInputs& in) {
        auto graph = graph_with_gbuffer(in.camera);
        gi_->add(*graph, in);
        run(*graph);
        return gi_->last_frame_reused();
    };
    lpv::FrameInputs in = inputs(camera);
    EXPECT_FALSE(frame(in));
    EXPECT_TRUE(frame(in));
    in.sun.direction = glm::normalize(in.sun.direction + glm::vec3(0.01f, 0.0f, 0.0f));
    EXPECT_FALSE(frame(in)) << "sun";
    EXPECT_TRUE(frame(in));
    gi_->settings.propagations = 8;
    EXPECT_FALSE(frame(in)) << "settings";
    EXPECT_TRUE(frame(in));
    // What only the resolve reads keeps the volumes.
    gi_->settings.intensity = 2.0f;
    gi_->settings.damping = true;
    gi_->settings.emitter_mask = false;
    gi_->settings.resolve = lpv::Resolve::Full;
    EXPECT_TRUE(frame(in)) << "resolve-only settings";
    // The finest cascade placed a cell further (as a camera moving out of its cell does, in a
    // scene larger than the cascade; the Cornell box is not).
    lpv::FrameInputs moved = in;
    moved.cascades = gi_->cascades();
    EXPECT_TRUE(frame(moved)) << "the same placement, given explicitly";
    moved.cascades[0].origin.x += moved.cascades[0].cell_size;
    EXPECT_FALSE(frame(moved)) << "cascades";
    EXPECT_TRUE(frame(moved));
    // Host geometry: version 0 never reuses; the same version does; a new one rebuilds.
    lpv::FrameInputs host = in;
    host.scene = nullptr;
    host.geometry = gpu_scene_->geometry();
    EXPECT_FALSE(frame(host));
    EXPECT_FALSE(frame(host)) << "version 0: unknown";
    host.geometry->version = 7;
    EXPECT_FALSE(frame(host));
    EXPECT_TRUE(frame(host));
    host.geometry->version = 8;
    EXPECT_FALSE(frame(host)) << "geometry changed";
    EXPECT_TRUE(frame(host));
    // The host's emitters: the same rules.
    auto emitters = std::make_shared<lpv::Emitters>();
    const glm::vec3 c = cornell_.bounds().center();
    emitters->triangles.push_back(
        {{c, c + glm::vec3(0.1f, 0, 0), c + glm::vec3(0, 0, 0.1f)}, {}, glm::vec3(1.0f)});
    host.emitters = emitters;
    EXPECT_FALSE(frame(host)) << "emitters added";
    EXPECT_FALSE(frame(host)) << "emitters of version 0: unknown";
    emitters->version = 3;
    EXPECT_FALSE(frame(host));
    EXPECT_TRUE(frame(host));
    emitters->version = 4;
    EXPECT_FALSE(frame(host)) << "emitters changed";
    EXPECT_TRUE(frame(host));
    host.emitters = nullptr;
    EXPECT_FALSE(frame(host)) << "emitters gone";
    gi_->settings.reuse = false;
    EXPECT_FALSE(frame(host));
    EXPECT_FALSE(frame(host)) << "reuse off";
}

TEST_F(HostContract, TheHostsEmittersLightItsGeometryAndABrokenOneIsANamedError) {
    // A 0.2 m lamp facing down just under the Cornell box's ceiling, white, as bright as the
    // box's own light.
    const scene::CameraMatrices camera = view(cornell_);
    const scene::Bounds b = cornell_.bounds();
    const glm::vec3 c(b.center().x, b.max.y - 0.05f * b.size().y, b.center().z);
    auto emitters = std::make_shared<lpv::Emitters>();
    for (const glm::vec3 corner : {glm::vec3(0.1f, 0, 0.1f), glm::vec3(-0.1f, 0, -0.1f)}) {
        emitters->triangles.push_back(
            {{c + corner, c + glm::vec3(0.1f, 0, -0.1f), c + glm::vec3(-0.1f, 0, 0.1f)},
             glm::vec3(0, -1, 0),
             glm::vec3(10.0f)});
    }
    const auto frame = [&](std::shared_ptr<const lpv::Emitters> e) {
        auto graph = graph_with_gbuffer(camera);
        lpv::FrameInputs in = inputs(camera);
        in.scene = nullptr;
        in.geometry = gpu_scene_->geometry();
        in.emitters = std::move(e);
        gi_->add(*graph, in);
        auto rb = read(*graph, eng::frame::kIndirect);
        run(*graph);
        return mean_rgb(rb->image());
    };
    const double without = frame(nullptr);
    const double with = frame(emitters);
    std::printf("the Cornell box's indirect light: %.4g, with the lamp %.4g (%zu points)\n",
                without, with, gi_->emitter_points(0).size());
    EXPECT_GT(with, 1.2 * without);
    EXPECT_GT(gi_->emitter_points(0).size(), 2u);
    emitters->triangles[1].radiance = glm::vec3(-1.0f);
    try {
        frame(emitters);
        ADD_FAILURE() << "accepted a negative radiance";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("triangle 1 has the radiance (-1, -1, -1)"),
                  std::string::npos)
            << e.what();
    }
}

TEST_F(HostContract, BadFrameInputsAndInstancesAreNamedErrors) {
    const scene::CameraMatrices camera = view(cornell_);
    const auto expect_error = [&](const std::string& what, const std::function<void()>& f) {
        try {
            f();
            ADD_FAILURE() << "accepted: " << what;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        }
    };
    // Before any frame, what a frame holds.
    lpv::LpvModule fresh(context(), lpv::Instance{"fresh", "fresh.gi", {}});
    expect_error("LPV 'fresh': no frame yet (call set_frame() or add())",
                 [&] { (void)fresh.cascades(); });
    expect_error("LPV instance: give it a name and a stage (got '' and 'gi')", [&] {
        lpv::LpvModule(context(), lpv::Instance{"", "gi", {}});
    });
    lpv::Instance unbound;
    unbound.bindings.normal.clear();
    expect_error("LPV instance 'lpv': a G-buffer binding is empty",
                 [&] { lpv::LpvModule(context(), unbound); });
    lpv::FrameInputs in = inputs(camera);
    in.geometry = gpu_scene_->geometry();
    expect_error("FrameInputs has both a scene and host geometry; give one",
                 [&] { gi_->set_frame(in); });
    in = inputs(camera);
    in.scene = nullptr;
    expect_error(
        "set_frame() needs geometry (FrameInputs::scene or ::geometry) or explicit "
        "cascades",
        [&] { gi_->set_frame(in); });
    in.geometry = gpu_scene_->geometry();
    in.geometry->draw = nullptr;
    expect_error("FrameInputs::geometry has no draw function", [&] { gi_->set_frame(in); });
    in.geometry = gpu_scene_->geometry();
    in.geometry->bounds.max.x = std::nanf("");
    expect_error("are not a box", [&] { gi_->set_frame(in); });
    in = inputs(camera);
    in.cascades.resize(2);
    expect_error("LPV: 2 cascades given, settings ask for 4", [&] { gi_->set_frame(in); });
    in = inputs(camera);
    in.sun.irradiance = -1.0f;
    expect_error("is not finite and >= 0", [&] { gi_->set_frame(in); });
    in = inputs(camera);
    in.sun.direction = glm::vec3(0.0f);
    expect_error("is not a finite non-zero vector", [&] { gi_->set_frame(in); });
}

TEST_F(HostContract, ABrokenMeshDrawIsANamedError) {
    frame::MeshDraw draw;
    draw.mesh.vertex_buffer = VkBuffer(uintptr_t(1));
    draw.mesh.index_buffer = VkBuffer(uintptr_t(1));
    draw.mesh.stride = 8;
    try {
        frame::check_mesh_draw(draw, "lpv.rsm");
        FAIL() << "accepted a stride of 8 bytes";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("stride is 8 bytes"), std::string::npos) << e.what();
    }
    draw.mesh.stride = 24;
    draw.mesh.normal_offset = 20;
    EXPECT_THROW(frame::check_mesh_draw(draw, "lpv.rsm"), Error);
}

// Channels of a and b (RGB and A) further apart than one rounding to f16 (a relative 2^-10, or
// the smallest subnormal step): a NaN, an infinity or a shape mismatch counts every channel.
size_t beyond_f16_rounding(const img::Image& a, const img::Image& b) {
    if (a.width != b.width || a.height != b.height) return a.pixels.size() + 1;
    size_t beyond = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) {
        const float x = a.pixels[i], y = b.pixels[i];
        const bool finite = std::isfinite(x) && std::isfinite(y);
        const float bound = std::max(std::abs(x), std::abs(y)) * (1.0f / 1024.0f) + 6.0e-8f;
        if (!finite || !(std::abs(x - y) <= bound)) ++beyond;
    }
    return beyond;
}

TEST_F(HostContract, AHostsOwnIndirectTargetIsWrittenInPlaceWithOrWithoutCopies) {
    // At half resolution the upsampling writes two pixels per store into a buffer that the node
    // copies into the target, where the target can be a copy's destination; a host's target
    // created without VK_IMAGE_USAGE_TRANSFER_DST_BIT gets the pixels one by one. Both give the
    // engine's own target's image, the copy exactly, the stores to an f16 rounding (their
    // conversion rounds differently); an odd size too, whose last column the buffer pads.
    for (const VkExtent2D size : {kSize, VkExtent2D{kSize.width - 1, kSize.height - 3}}) {
        SCOPED_TRACE(fmt::format("{}x{}", size.width, size.height));
        const scene::CameraMatrices camera = view(cornell_);
        // `usage` 0: the engine's own target; else a host's, imported, of that usage.
        const auto frame = [&](VkImageUsageFlags usage) {
            auto graph = std::make_unique<rg::RenderGraph>();
            direct_->set_frame({gpu_scene_.get(), camera, cornell_.lights.at(0), size});
            registry_.build_node(*graph, "direct.gbuffer");
            std::unique_ptr<vk::Image> target;
            if (usage != 0) {
                vk::ImageDesc d;
                d.format = eng::frame::kHdrFormat;
                d.extent = {size.width, size.height, 1};
                d.usage = usage;
                d.name = "host.indirect";
                target = std::make_unique<vk::Image>(context(), d);
                rg::ImportedImage imp;
                imp.image = target->handle();
                imp.view = target->view();
                imp.info = rg::ImageInfo::image_2d(d.format, size.width, size.height);
                imp.usage = usage;
                graph->blackboard().put(eng::frame::kIndirect,
                                        graph->import_image("host.indirect", imp));
            }
            lpv::FrameInputs in = inputs(camera);
            in.resolution = size;
            return indirect_of(*graph, in);
        };
        const VkImageUsageFlags stored = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                                         VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
        const img::Image own = frame(0);
        const img::Image copied = frame(stored | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
        const img::Image pixel_by_pixel = frame(stored);
        EXPECT_GT(mean_rgb(own), 0.0);
        EXPECT_EQ(beyond_f16_rounding(copied, own), 0u);
        EXPECT_TRUE(copied.pixels == own.pixels) << "the same buffer, the same copy";
        EXPECT_EQ(beyond_f16_rounding(pixel_by_pixel, own), 0u);
    }
}

TEST_F(HostContract, AGBufferImportInTheWrongFormatIsANamedError) {
    rg::RenderGraph graph;
    auto& bb = graph.blackboard();
    const auto image = [&](const char* name, VkFormat f) {
        bb.put(name,
               graph.create_image(name, rg::ImageInfo::image_2d(f, kSize.width, kSize.height)));
    };
    image(eng::frame::kAlbedo, eng::frame::kAlbedoFormat);
    image(eng::frame::kNormal, VK_FORMAT_R8G8B8A8_UNORM);  // a host's packed normals
    image(eng::frame::kDepth, eng::frame::kDepthFormat);
    try {
        gi_->add(graph, inputs(view(cornell_)));
        FAIL() << "accepted RGBA8 normals";
    } catch (const Error& e) {
        const std::string m = e.what();
        for (const char* part : {"lpv.resolve", "gbuffer.normal", "RGBA8_UNORM", "RGBA16F"}) {
            EXPECT_NE(m.find(part), std::string::npos) << m;
        }
    }
}

TEST_F(HostContract, AReversedDepthGBufferResolvesLikeTheStandardOne) {
    // The standard G-buffer's depth turned into reversed-Z (1 - d, with the matching projection),
    // given to a second instance that is told so.
    const scene::CameraMatrices camera = view(cornell_);
    scene::CameraMatrices reversed = camera;
    glm::mat4 flip(1.0f);
    flip[2][2] = -1.0f;
    flip[3][2] = 1.0f;  // z' = w - z: NDC depth 1 - d
    reversed.proj = flip * camera.proj;
    reversed.view_proj = reversed.proj * camera.view;
    reversed.inv_view_proj = glm::inverse(reversed.view_proj);

    lpv::Instance rz;
    rz.name = "lpv.rz";
    rz.stage = "gi.rz";
    rz.bindings.depth = "gbuffer.depth.reversed";
    rz.bindings.indirect = "lighting.indirect.rz";
    auto& gi_rz = registry_.add<lpv::LpvModule>(context(), rz);
    gi_rz.settings = gi_->settings;

    vk::SamplerDesc point;
    point.filter = VK_FILTER_NEAREST;
    point.mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    point.address = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    point.name = "test point";
    const vk::Sampler sampler(context(), point);
    auto graph = graph_with_gbuffer(camera);
    struct Data {
        rg::ImageHandle in, out;
    };
    const Data& flipped = graph->add_graphics_node<Data>(
        "test.reverse-depth",
        [&](rg::NodeBuilder& b, Data& d) {
            d.in = b.read(graph->blackboard().image(eng::frame::kDepth));
            d.out = b.depth(b.create_image(rz.bindings.depth,
                                           rg::ImageInfo::image_2d(eng::frame::kDepthFormat,
                                                                   kSize.width, kSize.height)),
                            rg::Attachment::cleared_depth(0.0f));
        },
        [&sampler](const Data& d, rg::NodeContext& ctx) {
            vk::GraphicsPipelineDesc desc;
            desc.vertex = "direct/fullscreen.vert";
            desc.fragment = "tests/reverse_depth.frag";
            desc.depth_test = desc.depth_write = true;
            desc.depth_compare = VK_COMPARE_OP_ALWAYS;
            ctx.bind(ctx.graphics_pipeline(desc), {{0, d.in, sampler.handle()}});
            ctx.draw(3);
        });
    graph->blackboard().put(rz.bindings.depth, flipped.out);
    gi_->add(*graph, inputs(camera));
    lpv::FrameInputs in = inputs(reversed);
    in.depth = lpv::DepthConvention::Reversed;
    gi_rz.add(*graph, in);
    auto standard = read(*graph, eng::frame::kIndirect);
    auto rb_rz = read(*graph, rz.bindings.indirect);
    run(*graph);
    ASSERT_GT(mean_rgb(standard->image()), 0.0);
    const double d = relative_difference(rb_rz->image(), standard->image());
    std::printf("reversed-Z vs standard depth: %.2g\n", d);
    EXPECT_LT(d, 1e-3);
}

TEST(HostRequirements, TheComputePathsNeedNoGeometryShader) {
    const auto needs = [](const vk::DeviceRequirements& r, vk::Feature f) {
        return std::find(r.features.begin(), r.features.end(), f) != r.features.end();
    };
    for (lpv::Propagator p : lpv::all_propagators()) {
        const bool graphics = std::string(lpv::to_string(p)).starts_with("graphics");
        EXPECT_EQ(needs(lpv::device_requirements(lpv::Injection::Compute, p),
                        vk::Feature::GeometryShader),
                  graphics)
            << lpv::to_string(p);
        EXPECT_TRUE(needs(lpv::device_requirements(lpv::Injection::Graphics, p),
                          vk::Feature::GeometryShader));
    }
    EXPECT_FALSE(needs(vk::engine_requirements(), vk::Feature::GeometryShader));
}

TEST(HostRequirements, ADeviceWithoutGeometryShadersRunsTheComputeGiAndRefusesTheGraphicsByName) {
    // A device made with only what compute injection and gather need: lavapipe has geometry
    // shaders, but they are not enabled, so the graphics nodes must refuse to set up.
    vk::ContextDesc desc;
    desc.app_name = "lpv compute only";
    desc.validation = true;
    desc.requirements =
        lpv::device_requirements(lpv::Injection::Compute, lpv::Propagator::ComputeGather);
    vk::Context context(desc);
    ASSERT_FALSE(context.has(vk::Feature::GeometryShader));
    register_test_shaders();
    vk::ShaderLibrary shaders(context);
    vk::PipelineCache pipelines(context, shaders);
    const scene::Scene cornell = scene::cornell_box();
    scene::GpuScene gpu_scene(context, cornell);
    mod::Registry registry(&context);
    auto& direct = registry.add<direct::DirectLightingModule>(context);
    auto& gi = registry.add<lpv::LpvModule>(context);
    const scene::CameraMatrices camera = view(cornell);
    lpv::FrameInputs in;
    in.scene = &gpu_scene;
    in.camera = camera;
    in.sun = cornell.lights.at(0);
    in.resolution = kSize;

    rg::RenderGraph graph;
    direct.set_frame({&gpu_scene, camera, in.sun, kSize});
    registry.build_node(graph, "direct.gbuffer");
    gi.add(graph, in);
    const rg::ImageHandle h = graph.blackboard().image(eng::frame::kIndirect);
    rg::ImageReadback rb(context, graph.resource(h.index).image, "indirect");
    rb.add_to(graph, h);
    {
        rg::GraphExecutor executor(context, pipelines);
        executor.run(graph.compile());
        executor.wait_idle();
    }
    EXPECT_GT(mean_rgb(rb.image()), 0.0);
    EXPECT_EQ(context.validation().errors(), 0u);

    rg::RenderGraph graphics;
    direct.set_frame({&gpu_scene, camera, in.sun, kSize});
    registry.build_node(graphics, "direct.gbuffer");
    gi.settings.injection = lpv::Injection::Graphics;
    try {
        gi.add(graphics, in);
        FAIL() << "graphics injection set up on a device without geometry shaders";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("lpv.inject.graphics"), std::string::npos) << m;
        EXPECT_NE(m.find("geometryShader"), std::string::npos) << m;
    }
    EXPECT_EQ(context.validation().errors(), 0u);
}

}  // namespace
}  // namespace eng::test
