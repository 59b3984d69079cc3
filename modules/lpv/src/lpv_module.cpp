#include "lpv/lpv_module.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "engine/frame/gbuffer.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "engine/vk/context.hpp"
#include "frame.hpp"

namespace lpv {

using eng::rg::RenderGraph;

namespace {

eng::vk::SamplerDesc clamp_sampler(VkFilter filter, const char* name) {
    eng::vk::SamplerDesc d;
    d.filter = filter;
    d.mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    d.address = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
    d.name = name;
    return d;
}

}  // namespace

Names::Names(std::string_view name) : instance(name) {
    rsm_flux = (*this)("rsm.flux");
    rsm_normal = (*this)("rsm.normal");
    rsm_transmitted = (*this)("rsm.transmitted");
    rsm_depth = (*this)("rsm.depth");
    vpl_flux = (*this)("rsm.vpl.flux");
    vpl_normal = (*this)("rsm.vpl.normal");
    vpl_depth = (*this)("rsm.vpl.depth");
    vpl_transmitted = (*this)("rsm.vpl.transmitted");
    gv = (*this)("gv");
    gv_offset = (*this)("gv.offset");
    sky = (*this)("sky");
    fog_source = (*this)("fog.source");
    for (int i = 0; i < 4; ++i) {
        const char c[2] = {"rgbm"[i], 0};
        injected[size_t(i)] = (*this)(std::string("injected.") + c);
        accum[size_t(i)] = (*this)(std::string("accum.") + c);
        bounces[size_t(i)] = (*this)(std::string("bounces.") + c);
        floor[size_t(i)] = (*this)(std::string("floor.accum.") + c);
    }
}

std::string Names::operator()(std::string_view what) const {
    return instance + "." + std::string(what);
}

LpvModule::LpvModule(eng::vk::Context& context, Instance instance)
    : context_(context)
    , instance_(std::move(instance))
    , names_(instance_.name)
    , point_(context, clamp_sampler(VK_FILTER_NEAREST, "lpv point"))
    , linear_(context, clamp_sampler(VK_FILTER_LINEAR, "lpv linear")) {
    if (instance_.name.empty() || instance_.stage.empty()) {
        eng::fail("LPV instance: give it a name and a stage (got '{}' and '{}')", instance_.name,
                  instance_.stage);
    }
    const Bindings& b = instance_.bindings;
    for (const std::string* name : {&b.albedo, &b.normal, &b.depth, &b.indirect}) {
        if (name->empty())
            eng::fail("LPV instance '{}': a G-buffer binding is empty", instance_.name);
    }
    eng::vk::register_embedded_shaders(embedded_shaders());
}

LpvModule::~LpvModule() = default;

namespace {

// Everything: RSM (clip distances of its tiles), voxelization (fragment atomics), compute
// injection and propagation, resolve.
eng::vk::DeviceRequirements common_requirements() {
    eng::vk::DeviceRequirements r;
    r.require(eng::vk::Feature::ShaderClipDistance)  // instanced RSM and voxelization tiles
        .require(eng::vk::Feature::FragmentStoresAndAtomics);  // voxelization
    // Float atomics make compute injection, voxelization and scatter exact adds; without them
    // they fall back to fixed point with integer atomics (Settings::atomics).
    r.want(eng::vk::Feature::ShaderBufferFloat32AtomicAdd);
    return r;
}

bool graphics(Propagator p) {
    return p == Propagator::GraphicsGather || p == Propagator::GraphicsScatter;
}

}  // namespace

eng::vk::DeviceRequirements device_requirements(Injection injection, Propagator propagator) {
    eng::vk::DeviceRequirements r = common_requirements();
    if (injection == Injection::Graphics || graphics(propagator)) {
        r.require(eng::vk::Feature::GeometryShader);  // points into cells, passes into layers
    }
    if (injection == Injection::Graphics) {
        // Points placed in their layers by the vertex shader, without the geometry shader.
        r.want(eng::vk::Feature::ShaderOutputLayer);
    }
    if (graphics(propagator)) {
        r.require(eng::vk::Feature::IndependentBlend);  // overwritten next volume, added accum
    }
    return r;
}

eng::vk::DeviceRequirements device_requirements() {
    return device_requirements(Injection::Graphics, Propagator::GraphicsGather);
}

eng::vk::DeviceRequirements LpvModule::requirements() const {
    return common_requirements();
}

void LpvModule::require_features(const std::string& node,
                                 std::initializer_list<eng::vk::Feature> features) const {
    for (eng::vk::Feature f : features) {
        if (!context_.has(f)) {
            eng::fail(
                "{} needs the device feature {}, which this device was created without; use the "
                "compute injection and propagators, or create the device with "
                "lpv::device_requirements(Injection::Graphics, Propagator::GraphicsGather)",
                node, eng::vk::feature_name(f));
        }
    }
}

const Frame& LpvModule::last_frame() const {
    if (!frame_) eng::fail("LPV '{}': no frame yet (call set_frame() or add())", instance_.name);
    return *frame_;
}

LpvModule::FramePtr LpvModule::frame_for_setup(std::string_view node) const {
    if (!frame_) {
        eng::fail("{}: call set_frame() on the LPV module before building its nodes", names_(node));
    }
    return frame_;
}

const std::vector<CascadeGrid>& LpvModule::cascades() const {
    return last_frame().cascades;
}
const Uniforms& LpvModule::uniforms() const {
    return last_frame().uniforms;
}
VkFormat LpvModule::volume_format() const {
    return last_frame().volume_format();
}
bool LpvModule::float_atomics() const {
    return last_frame().float_atomics;
}
float LpvModule::fixed_point_scale() const {
    return last_frame().uniforms.params.w;
}
float LpvModule::volume_scale() const {
    return last_frame().volume_scale;
}
const std::vector<Vpl>& LpvModule::emitter_points(uint32_t cascade) const {
    static const std::vector<Vpl> none;
    const Frame& f = last_frame();
    return f.emitters ? f.emitters->cascades.at(cascade).points : none;
}
float LpvModule::emitter_spacing(uint32_t cascade) const {
    const Frame& f = last_frame();
    return f.emitters ? f.emitters->cascades.at(cascade).spacing : 0.0f;
}

std::shared_ptr<const EmitterBuffer> LpvModule::emitter_buffer(const FrameInputs& inputs,
                                                               const std::vector<float>& spacings) {
    if (!inputs.emitters && !inputs.scene) return nullptr;
    const uint64_t version = inputs.emitters ? inputs.emitters->version : 0;
    const bool known = !inputs.emitters || version != 0;  // an engine scene does not change
    const bool same_source = inputs.emitters
                                 ? emitters_.host.lock() == inputs.emitters
                                 : emitters_.host.expired() && emitters_.scene == inputs.scene;
    if (known && same_source && emitters_.version == version && emitters_.spacings == spacings) {
        return emitters_.buffer;
    }
    std::vector<EmissiveTriangle> of_scene;
    if (!inputs.emitters) of_scene = scene_emitters(inputs.scene->scene());
    const std::span<const EmissiveTriangle> triangles =
        inputs.emitters ? std::span(inputs.emitters->triangles) : std::span(of_scene);
    auto b = std::make_shared<EmitterBuffer>();
    std::vector<glm::vec4> data;
    for (const float spacing : spacings) {
        EmitterPoints points = sample_emitters(triangles, spacing);
        b->offsets.push_back(uint32_t(data.size() / 3));
        glm::dvec3 flux(0.0);
        for (const Vpl& p : points.points) {
            data.push_back(glm::vec4(p.position, 1.0f));
            data.push_back(glm::vec4(p.normal, 0.0f));
            data.push_back(glm::vec4(p.flux, 0.0f));
            flux += glm::dvec3(p.flux);
        }
        // The cascade's cell is twice the spacing asked: the fixed-point range needs the most
        // flux per unit of a cell's cross-section that any cascade's points inject.
        const double area = 4.0 * double(spacing) * double(spacing);
        b->max_flux_per_area =
            std::max(b->max_flux_per_area, float(std::max({flux.r, flux.g, flux.b}) / area));
        b->peak_radiance = points.peak_radiance;
        b->cascades.push_back(std::move(points));
    }
    std::shared_ptr<const EmitterBuffer> result;
    if (!data.empty()) {
        eng::vk::BufferDesc desc;
        desc.size = data.size() * sizeof(glm::vec4);
        desc.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
        desc.memory = eng::vk::MemoryUsage::Upload;
        desc.name = names_("emitters");
        b->buffer = eng::vk::Buffer(context_, desc);
        std::memcpy(b->buffer.mapped(), data.data(), desc.size);
        b->buffer.flush();
        result = std::move(b);
    }
    emitters_ = {inputs.emitters ? nullptr : inputs.scene, inputs.emitters, version, spacings,
                 result};
    return result;
}

void LpvModule::register_nodes(eng::mod::Registry& registry) {
    const Names& n = names_;
    const Bindings& io = instance_.bindings;
    const std::vector<std::string> rsm{n.rsm_flux, n.rsm_normal, n.rsm_depth};
    const std::vector<std::string> volumes(n.injected.begin(), n.injected.end());
    std::vector<std::string> injected = volumes;
    injected.push_back(n.gv);
    const std::vector<std::string> accum(n.accum.begin(), n.accum.end());
    const auto node = [&](const char* what, std::vector<std::string> in,
                          std::vector<std::string> out, auto build, const char* description) {
        registry.add_node(
            {n(what), std::move(in), std::move(out),
             [this, build, what](RenderGraph& g) { (this->*build)(g, frame_for_setup(what)); },
             description});
    };
    node("rsm", {}, rsm, &LpvModule::add_rsm,
         "reflective shadow maps of every cascade, instanced into tiles");
    node("voxelize", {}, {n.gv, n.gv_offset}, &LpvModule::add_voxelize,
         "the frame's geometry into the geometry volume's face coverage");
    node(
        "resolve",
        {io.albedo, io.normal, io.depth, accum[0], accum[1], accum[2], accum[3], n.gv, n.gv_offset},
        {io.indirect}, &LpvModule::add_resolve, "indirect diffuse light at every pixel");
    node("sky", {}, {n.sky}, &LpvModule::add_sky,
         "the sky light's volume: depth views from the sky, then what every cell sees of it");
    registry.add_variant({instance_.stage + ".sky",
                          "on",
                          {n("sky")},
                          "light from a uniform sky (Settings::sky_light; build before the "
                          "resolve)"});
    registry.add_variant({instance_.stage + ".sky", "off", {}, "no sky light"});
    node("glossy", {io.albedo, io.normal, io.depth, io.indirect, accum[0], n.gv}, {io.indirect},
         &LpvModule::add_glossy,
         "glossy reflections: the LPV's light along every glossy pixel's reflected view ray");
    registry.add_variant({instance_.stage + ".glossy",
                          "on",
                          {n("glossy")},
                          "glossy reflections (Settings::glossy; build after the resolve)"});
    registry.add_variant({instance_.stage + ".glossy", "off", {}, "no glossy reflections"});
    registry.add_node({n("fog"),
                       {io.frame, io.depth},
                       {io.frame},
                       [this](RenderGraph& g) { add_fog(g); },
                       "fog (Settings::fog): the composed frame attenuated along every view ray, "
                       "with the sun's and the LPV's light it scatters; after the compose"});
    const std::string& stage = instance_.stage;
    for (Injection i : all_injections()) {
        const std::string what = std::string("inject.") + to_string(i);
        registry.add_node(
            {n(what), rsm, volumes,
             [this, i, what](RenderGraph& g) {
                 const FramePtr f = frame_for_setup(what);
                 add_injection(g, f, i);
                 if (f->settings.floor_volumes) add_vpl_injection(g, floor_frame(f), i);
             },
             i == Injection::Compute
                 ? "the RSM merged into VPLs (Settings::rsm_supersample), and those into the "
                   "volumes with compute atomics"
                 : "the RSM merged into VPLs (Settings::rsm_supersample), and those into the "
                   "volumes as points with additive blending"});
        registry.add_variant({stage + ".injection",
                              to_string(i),
                              {n(what)},
                              std::string(to_string(i)) + " injection"});
    }
    for (Propagator p : all_propagators()) {
        const std::string what = std::string("propagate.") + to_string(p);
        static const char* const descriptions[] = {
            "compute: every cell gathers from its 6 neighbours",
            "compute: every cell adds into its 6 neighbours with atomics",
            "compute: every cell writes its 6 contributions into slots, a pass sums them",
            ("graphics: a layered pass per iteration over the tiles that have work, every cell "
             "gathers"),
            "graphics: a point per cell of the lit tiles per iteration, scattered with blending"};
        registry.add_node({n(what), injected, accum,
                           [this, p, what](RenderGraph& g) {
                               const FramePtr f = frame_for_setup(what);
                               add_propagation(g, f, p);
                               // Where the injection's node injected the floors' volumes
                               // (a graph given its own injected light has none).
                               if (f->settings.floor_volumes &&
                                   g.blackboard().has(floor_names(f->names).injected[0])) {
                                   add_floor_propagation(g, f, p);
                               }
                               if (f->settings.bounces > 1) add_bounces(g, f);
                           },
                           descriptions[int(p)]});
        registry.add_variant(
            {stage + ".propagation", to_string(p), {n(what)}, descriptions[int(p)]});
    }
    for (const std::string& v : variant_names()) {
        Settings pair;
        apply_variant(pair, v);
        registry.add_variant(
            {stage,
             v,
             {n("rsm"), n("voxelize"), n(std::string("inject.") + to_string(pair.injection)),
              n(std::string("propagate.") + to_string(pair.propagator)), n("resolve")},
             std::string("LPV, ") + to_string(pair.injection) + " injection and " +
                 to_string(pair.propagator) + " propagation"});
    }
}

void LpvModule::add_injection(RenderGraph& graph, const FramePtr& f, Injection injection) {
    // The merge here, not with the RSM: after the voxelization, so that lavapipe can still
    // rasterize the RSM while it voxelizes. Straight after the RSM (a compute pass that waits
    // for it), the atrium's frame at 1024x600 took 340-370 ms against 240 (5 runs each); with
    // nothing merged but the voxelization put before the RSM, 320-355 ms.
    add_rsm_vpls(graph, f);
    add_vpl_injection(graph, f, injection);
}

void LpvModule::add_vpl_injection(RenderGraph& graph, const FramePtr& f, Injection injection) {
    if (injection == Injection::Compute) {
        add_inject_compute(graph, f);
    } else {
        add_inject_graphics(graph, f);
    }
}

void LpvModule::add_propagation(RenderGraph& graph, const FramePtr& f, Propagator propagator) {
    switch (propagator) {
        case Propagator::ComputeGather:
            return add_propagate_compute_gather(graph, f);
        case Propagator::ComputeScatter:
            return add_propagate_compute_scatter(graph, f, false);
        case Propagator::ComputeScatterSlots:
            return add_propagate_compute_scatter(graph, f, true);
        case Propagator::GraphicsGather:
            return add_propagate_graphics_gather(graph, f);
        case Propagator::GraphicsScatter:
            return add_propagate_graphics_scatter(graph, f);
    }
    eng::fail("LPV: propagator {} is not one of the enum's values", int(propagator));
}

namespace {

// The frame restricted to some of its cascades, for a build that keeps the others: the same
// settings and uniforms (the fixed-point scale included, so that a cascade built alone holds the
// numbers it holds when built with the rest), its cascades renumbered in the given order. A
// cascade's light depends on nothing but its own placement: each has its own RSM view (a tile
// rendered for it, or one it shares with a cascade of the same view), voxelization and volume,
// and no propagation crosses from one into another.
std::shared_ptr<const Frame> cascade_subset(const Frame& f, const std::vector<uint32_t>& which) {
    auto s = std::make_shared<Frame>(f);
    s->settings.cascades = uint32_t(which.size());
    s->cascades.clear();
    uint32_t emitter_points = 0;
    for (size_t j = 0; j < which.size(); ++j) {
        s->cascades.push_back(f.cascades[which[j]]);
        s->uniforms.cascade[j] = f.uniforms.cascade[which[j]];
        s->sky.cascade[j] = f.sky.cascade[which[j]];
        s->sky.reach[j] = f.sky.reach[which[j]];
        const glm::uvec2 range = emitter_range(f.uniforms, which[j]);
        set_emitter_range(s->uniforms, uint32_t(j), range);
        emitter_points += range.y;
    }
    for (size_t j = which.size(); j < size_t(kMaxCascades); ++j) {
        set_emitter_range(s->uniforms, uint32_t(j), glm::uvec2(0u));
    }
    s->uniforms.emission.x = float(emitter_points);
    // The subset's own tiles: the shared ones may have been another cascade's.
    if (f.geometry) {
        assign_rsm_tiles(s->uniforms, uint32_t(which.size()), rsm_supersample(f.settings) > 1);
        assign_voxel_tiles(s->uniforms, uint32_t(which.size()));
    }
    s->uniforms.dims.y = s->sky.dims.y = uint32_t(which.size());
    assign_sky_tiles(s->sky, uint32_t(which.size()));
    return s;
}

}  // namespace

eng::rg::ImageHandle LpvModule::add(RenderGraph& graph, const FrameInputs& inputs) {
    set_frame(inputs);
    const FramePtr f = frame_;
    last_built_ = cascades_to_build(*f, inputs);
    if (!last_built_.empty()) {
        // Everything up to the propagation for the cascades to build only; the resolve reads
        // every cascade, from the kept volumes where reuse is on.
        const FramePtr build =
            last_built_.size() < f->cascades.size() ? cascade_subset(*f, last_built_) : f;
        add_rsm(graph, build);
        add_voxelize(graph, build);
        add_injection(graph, build, build->settings.injection);
        add_propagation(graph, build, build->settings.propagator);
        if (f->settings.floor_volumes) {
            add_vpl_injection(graph, floor_frame(build), build->settings.injection);
            add_floor_propagation(graph, build, build->settings.propagator);
        }
        if (f->settings.bounces > 1) add_bounces(graph, build);
        if (f->settings.sky_light) add_sky(graph, build);
        if (f->settings.fog > 0.0f) add_fog_volumes(graph, build);
        if (f->settings.reuse) keep_volumes(graph, *f, *build, last_built_, inputs);
    }
    if (f->settings.reuse) import_kept(graph, *f);
    add_resolve(graph, f);
    if (f->settings.glossy) add_glossy(graph, f);
    return graph.blackboard().image(instance_.bindings.indirect);
}

namespace {

std::string kept_name(const Frame& f, size_t i) {
    return f.kept_volumes()[i] + ".kept";
}

bool same_cascade(const CascadeGrid& a, const CascadeGrid& b) {
    return a.origin == b.origin && a.cell_size == b.cell_size && a.n == b.n;
}

// Written by a copy, sampled by the resolve, read back by whoever captures the accumulation.
constexpr VkImageUsageFlags kKeptUsage =
    VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;

// Where every frame leaves the kept volumes, and where the next finds them.
const eng::rg::ResourceState kKeptState{VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
                                        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                        VK_ACCESS_2_SHADER_SAMPLED_READ_BIT};

}  // namespace

std::vector<uint32_t> LpvModule::cascades_to_build(const Frame& f,
                                                   const FrameInputs& inputs) const {
    std::vector<uint32_t> all(f.cascades.size());
    for (uint32_t c = 0; c < all.size(); ++c) all[c] = c;
    if (!f.settings.reuse || inputs.rebuild || !kept_.valid) return all;
    const bool same_geometry =
        inputs.scene ? inputs.scene == kept_.scene
                     : inputs.geometry && inputs.geometry->version != 0 && !kept_.scene &&
                           inputs.geometry->version == kept_.geometry_version;
    const bool same_emitters =
        inputs.emitters == kept_.emitters.lock() &&
        (!inputs.emitters ||
         (inputs.emitters->version != 0 && inputs.emitters->version == kept_.emitters_version));
    const eng::scene::DirectionalLight& a = inputs.sun;
    const eng::scene::DirectionalLight& b = kept_.sun;
    if (!same_geometry || !same_emitters || !same_volumes(f.settings, kept_.settings) ||
        a.direction != b.direction || a.color != b.color || a.irradiance != b.irradiance ||
        f.cascades.size() != kept_.cascades.size()) {
        return all;
    }
    // A cascade's GV also depends on the grid it is voxelized on, and its sky light on the view
    // it reads, which the cascades holding the whole scene share (voxel_grids, sky_uniforms):
    // one that stops holding it changes theirs.
    std::vector<uint32_t> moved;
    for (uint32_t c : all) {
        if (!same_cascade(f.cascades[c], kept_.cascades[c]) ||
            f.uniforms.cascade[c].voxel_grid != kept_.voxel_grids[c] ||
            (f.settings.sky_light && f.sky.cascade[c] != kept_.sky_views[c])) {
            moved.push_back(c);
        }
    }
    return moved;
}

void LpvModule::keep_volumes(RenderGraph& graph, const Frame& full, const Frame& built,
                             const std::vector<uint32_t>& cascades, const FrameInputs& inputs) {
    const uint32_t n = full.settings.grid;
    const eng::rg::ImageInfo info = full.volume_info();
    const std::vector<std::string> volumes = full.kept_volumes();
    if (kept_.images.size() != volumes.size() || !(kept_.info == info)) {
        kept_.images.clear();
        for (const std::string& name : volumes) {
            eng::vk::ImageDesc d;
            d.type = VK_IMAGE_TYPE_3D;
            d.format = info.format;
            d.extent = info.extent;
            d.usage = kKeptUsage;
            d.name = name + ".kept";
            kept_.images.push_back(std::make_unique<eng::vk::Image>(context_, d));
        }
        kept_.info = info;
        kept_.fresh = true;
    }
    struct Data {
        std::vector<eng::rg::ImageHandle> from, to;
    };
    auto& bb = graph.blackboard();
    // Built cascade j (at j n along X in the built volumes) goes to its own place in the kept.
    std::vector<VkImageCopy> regions;
    for (size_t j = 0; j < cascades.size(); ++j) {
        VkImageCopy region{};
        region.srcSubresource = region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.srcOffset = {int32_t(j * n), 0, 0};
        region.dstOffset = {int32_t(cascades[j] * n), 0, 0};
        region.extent = {n, n, n};
        regions.push_back(region);
    }
    const Data& data = graph.add_transfer_node<Data>(
        built.names("keep"),
        [&](eng::rg::NodeBuilder& b, Data& d) {
            for (size_t i = 0; i < volumes.size(); ++i) {
                d.from.push_back(b.read(bb.image(volumes[i]), eng::rg::Usage::TransferSrc));
                // The cascades not built this frame stay as they were.
                d.to.push_back(b.modify(kept_image(graph, full, i), eng::rg::Usage::TransferDst));
            }
        },
        [regions](const Data& d, eng::rg::NodeContext& ctx) {
            for (size_t i = 0; i < d.from.size(); ++i) {
                vkCmdCopyImage(ctx.cmd(), ctx.image(d.from[i]), ctx.layout(d.from[i]),
                               ctx.image(d.to[i]), ctx.layout(d.to[i]), uint32_t(regions.size()),
                               regions.data());
            }
        });
    for (size_t i = 0; i < volumes.size(); ++i) bb.put(kept_name(full, i), data.to[i]);
    kept_.cascades.resize(full.cascades.size());
    kept_.voxel_grids.resize(full.cascades.size());
    kept_.sky_views.resize(full.cascades.size());
    for (size_t j = 0; j < cascades.size(); ++j) {
        kept_.cascades[cascades[j]] = built.cascades[j];
        kept_.voxel_grids[cascades[j]] = built.uniforms.cascade[j].voxel_grid;
        kept_.sky_views[cascades[j]] = built.sky.cascade[j];
    }
    kept_.valid = true;
    kept_.fresh = false;
    kept_.settings = full.settings;
    kept_.sun = inputs.sun;
    kept_.scene = inputs.scene;
    kept_.geometry_version = inputs.geometry ? inputs.geometry->version : 0;
    kept_.emitters = inputs.emitters;
    kept_.emitters_version = inputs.emitters ? inputs.emitters->version : 0;
}

eng::rg::ImageHandle LpvModule::kept_image(RenderGraph& graph, const Frame& f, size_t i) const {
    // Imported once per graph: its latest version is on the blackboard.
    auto& bb = graph.blackboard();
    const std::string name = kept_name(f, i);
    if (bb.has(name)) return bb.image(name);
    const eng::rg::ImageInfo& info = kept_.info;
    eng::rg::ImportedImage im;
    im.image = kept_.images.at(i)->handle();
    im.view = kept_.images.at(i)->view();
    im.info = eng::rg::ImageInfo::image_3d(info.format, info.extent.width, info.extent.height,
                                           info.extent.depth);
    im.usage = kKeptUsage;
    im.initial = kept_.fresh ? eng::rg::ResourceState{} : kKeptState;
    im.final = kKeptState;
    const eng::rg::ImageHandle h = graph.import_image(name, im, eng::rg::Lifetime::Persistent);
    bb.put(name, h);
    return h;
}

void LpvModule::import_kept(RenderGraph& graph, const Frame& f) {
    const std::vector<std::string> volumes = f.kept_volumes();
    for (size_t i = 0; i < volumes.size(); ++i)
        graph.blackboard().put(volumes[i], kept_image(graph, f, i));
}

void LpvModule::set_frame(const FrameInputs& inputs) {
    validate(settings);
    auto f = std::make_shared<Frame>();
    f->settings = settings;
    f->names = names_;
    f->bindings = instance_.bindings;
    f->resolution = inputs.resolution;
    if (inputs.scene && inputs.geometry) {
        eng::fail("LPV '{}': FrameInputs has both a scene and host geometry; give one",
                  instance_.name);
    }
    if (!inputs.scene && !inputs.geometry && inputs.cascades.empty()) {
        eng::fail(
            "LPV '{}': set_frame() needs geometry (FrameInputs::scene or ::geometry) or "
            "explicit cascades",
            instance_.name);
    }
    // The robust bounds of an engine scene take a pass over its vertices: once per scene.
    if (inputs.scene) {
        f->geometry = inputs.scene->geometry();
        if (auto_cell_.scene != inputs.scene) {
            auto_cell_.scene = inputs.scene;
            auto_cell_.robust = robust_bounds(inputs.scene->scene());
        }
        f->geometry->robust_bounds = auto_cell_.robust;
    } else if (inputs.geometry) {
        f->geometry = inputs.geometry;
        if (!f->geometry->draw) {
            eng::fail("LPV '{}': FrameInputs::geometry has no draw function", instance_.name);
        }
        const eng::scene::Bounds& b = f->geometry->bounds;
        for (int i = 0; i < 3; ++i) {
            if (!std::isfinite(b.min[i]) || !std::isfinite(b.max[i]) || b.min[i] > b.max[i]) {
                eng::fail(
                    "LPV '{}': the geometry's bounds ({}, {}, {}) .. ({}, {}, {}) are not a box",
                    instance_.name, b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z);
            }
        }
    }
    const eng::scene::Bounds bounds = f->geometry ? f->geometry->bounds : eng::scene::Bounds{};
    if (!inputs.cascades.empty()) {
        f->cascades = inputs.cascades;
        if (f->cascades.size() != settings.cascades) {
            eng::fail("LPV: {} cascades given, settings ask for {}", f->cascades.size(),
                      settings.cascades);
        }
    } else {
        float cell = settings.cell_size;
        if (cell <= 0.0f) {
            cell = auto_cell_size(bounds, f->geometry->robust_bounds.value_or(bounds));
        }
        f->cascades =
            place_cascades(inputs.camera.position, cell, settings.cascades, settings.grid, bounds);
    }
    switch (settings.atomics) {
        case Atomics::Auto:
            f->float_atomics = context_.has(eng::vk::Feature::ShaderBufferFloat32AtomicAdd);
            break;
        case Atomics::Float:
            if (!context_.has(eng::vk::Feature::ShaderBufferFloat32AtomicAdd)) {
                eng::fail(
                    "LPV atomics = float, but the device has no shaderBufferFloat32AtomicAdd "
                    "(VK_EXT_shader_atomic_float); choose auto or fixed-point");
            }
            f->float_atomics = true;
            break;
        case Atomics::FixedPoint:
            f->float_atomics = false;
            break;
    }

    // The emitters' points of each cascade at half its cell, so that every cell an emitter
    // crosses gets several (lpv/emitters.hpp).
    std::vector<float> spacings;
    for (const CascadeGrid& g : f->cascades) spacings.push_back(0.5f * g.cell_size);
    f->emitters = emitter_buffer(inputs, spacings);

    const eng::scene::DirectionalLight& sun = inputs.sun;
    // Any finite sun: the volumes are relative to it (volume_scale), so no upper limit here.
    if (const auto problem =
            eng::scene::light_problem(sun, std::numeric_limits<float>::infinity())) {
        eng::fail("LPV: {}", *problem);
    }
    const glm::vec3 e = sun.color * sun.irradiance;
    float peak = std::max({e.r, e.g, e.b});
    // Emitters: at least the irradiance under one as wide as the sky, so that their light is
    // as far from the 16-bit floats' limit as the sun's.
    if (f->emitters) {
        const glm::vec3 l = f->emitters->peak_radiance;
        peak = std::max(peak, 3.14159265f * std::max({l.r, l.g, l.b}));
    }
    f->volume_scale = peak > 0.0f ? peak : 1.0f;

    Uniforms u;
    const glm::vec3 travel = glm::normalize(sun.direction);
    float max_area = 0.0f;
    for (size_t c = 0; c < f->cascades.size(); ++c) {
        const CascadeGrid& g = f->cascades[c];
        CascadeUniform& cu = u.cascade[c];
        cu.origin_cell = glm::vec4(g.origin, g.cell_size);
        // Light propagates within a cell of the scene's bounds (propagation_box). With fog the
        // whole cascade: the march lights the air beyond the scene with what leaves it.
        PropagationBox box{glm::ivec3(0), glm::ivec3(int(g.n) - 1)};
        if (f->geometry && !(settings.fog > 0.0f)) box = propagation_box(g, bounds);
        cu.box_min = glm::ivec4(box.first, 0);
        cu.box_max = glm::ivec4(box.last, 0);
        if (f->geometry) {
            const RsmView view =
                rsm_view(g, travel, settings.rsm_size, rsm_supersample(settings), bounds);
            cu.rsm_view_proj = view.view_proj;
            cu.rsm_inv_view_proj = view.inv_view_proj;
            cu.rsm.x = view.texel_area;
            // Per unit of the cell's cross-section, as the volumes store it.
            const float texels = float(rsm_render_size(settings));
            max_area =
                std::max(max_area, view.texel_area * texels * texels / (g.cell_size * g.cell_size));
        }
    }
    if (f->geometry) {
        assign_rsm_tiles(u, uint32_t(f->cascades.size()), rsm_supersample(settings) > 1);
        const std::vector<glm::vec4> grids = voxel_grids(f->cascades, bounds);
        for (size_t c = 0; c < grids.size(); ++c) u.cascade[c].voxel_grid = grids[c];
        assign_voxel_tiles(u, uint32_t(f->cascades.size()));
    }
    uint32_t flags = 0;
    if (settings.occlusion) flags |= kFlagOcclusion;
    if (settings.propagation == Propagation::Pencil) flags |= kFlagPencil;
    if (settings.propagation == Propagation::DirectionPreserving) flags |= kFlagDirectionPreserving;
    if (settings.emitter_mask) flags |= kFlagEmitterMask;
    if (inputs.depth == DepthConvention::Reversed) flags |= kFlagReversedDepth;
    u.dims = glm::uvec4(settings.grid, settings.cascades, settings.rsm_size, flags);
    u.sun_direction = glm::vec4(travel, 0.0f);
    u.sun_irradiance = glm::vec4(e / f->volume_scale, 0.0f);
    const uint32_t height = std::max(inputs.resolution.height, 1u);
    // About 256 G-buffer rows feed the geometry volume, whatever the resolution.
    const uint32_t stride = std::max(1u, height / 256u);
    u.params = glm::vec4(settings.intensity * f->volume_scale, float(stride),
                         2.0f * std::tan(inputs.camera.vertical_fov * 0.5f) / float(height), 1.0f);
    // Fixed point: the most flux a cascade can hold is everything its RSM sees reflected,
    // E * area (albedo <= 1); coefficients stay below a third of it, the emitter mask's W is at
    // most all of it (luminance <= the largest channel), and a compensated step changes the
    // total by at most kStepGrowth (tests/lpv/propagation_test.cpp). Keep 2x headroom below 2^31.
    // The emitters add all their flux to each cascade.
    const float emitted = f->emitters ? f->emitters->max_flux_per_area / f->volume_scale : 0.0f;
    const float max_flux =
        settings.max_flux > 0.0f
            ? settings.max_flux
            : std::max(std::max({u.sun_irradiance.r, u.sun_irradiance.g, u.sun_irradiance.b}) *
                               max_area +
                           emitted,
                       1e-12f);
    const float growth = std::pow(kStepGrowth, float(settings.propagations));
    u.params.w = std::exp2(std::floor(std::log2(0.5f * 2147483647.0f / (max_flux * growth))));
    u.camera_inv_view_proj = inputs.camera.inv_view_proj;
    u.camera_position = glm::vec4(inputs.camera.position, 1.0f);
    u.resolution = glm::uvec4(inputs.resolution.width, inputs.resolution.height, 0, 0);
    u.fog = glm::vec4(settings.fog, f->volume_scale, 0.0f, 0.0f);
    if (f->emitters) {
        uint32_t points = 0;
        for (uint32_t c = 0; c < f->emitters->cascades.size(); ++c) {
            const uint32_t count = uint32_t(f->emitters->cascades[c].points.size());
            set_emitter_range(u, c, glm::uvec2(f->emitters->offsets[c], count));
            points += count;
        }
        u.emission = glm::vec4(float(points), 1.0f / f->volume_scale, 0.0f, 0.0f);
    }
    if (settings.sky_light) {
        const glm::vec3 sky = inputs.sky_radiance;
        if (!std::isfinite(sky.r) || !std::isfinite(sky.g) || !std::isfinite(sky.b) ||
            std::min({sky.r, sky.g, sky.b}) < 0.0f ||
            std::max({sky.r, sky.g, sky.b}) > kMaxSkyRadiance) {
            eng::fail(
                "LPV '{}': the sky's radiance ({}, {}, {}) W/(m^2 sr) must be finite, not "
                "negative and at most {} (FrameInputs::sky_radiance, lpv::kMaxSkyRadiance)",
                instance_.name, sky.r, sky.g, sky.b, kMaxSkyRadiance);
        }
        u.sky = glm::vec4(sky / f->volume_scale, 0.0f);
        f->sky = sky_uniforms(f->cascades, bounds, settings.grid);
    }
    f->uniforms = u;
    frame_ = std::move(f);
}

}  // namespace lpv
