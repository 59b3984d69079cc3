#pragma once
// The Light Propagation Volumes module. Its nodes and their contract (blackboard names, for the
// default instance "lpv"; another instance's names start with its own name, see Names):
//
//   lpv.rsm              (graphics, instanced per RSM tile)    -> lpv.rsm.flux/normal/depth
//                        the frame's geometry                  (+ lpv.rsm.transmitted with
//                                                              Settings::translucency)
//   lpv.voxelize         (transfer, graphics instanced per cascade and axis, compute)
//                        the frame's geometry                  -> lpv.gv, lpv.gv.offset
//   lpv.inject.compute   (compute, 3 passes: clear, RSM, pack)
//   lpv.inject.graphics  (graphics, points with additive blending; geometry shader)
//                        lpv.rsm.*, the emitters' points       -> lpv.injected.r/g/b/m
//                        (FrameInputs::emitters, a buffer of the module's own)
//   lpv.propagate.compute-gather | compute-scatter | compute-scatter-slots | graphics-gather |
//   graphics-scatter     lpv.injected.*, lpv.gv                -> lpv.accum.r/g/b/m
//   lpv.bounce<k>, lpv.bounce<k>.propagate.*, lpv.bounce<k>.sum (compute and the propagator's;
//                        Settings::bounces > 1) lpv.accum.*, lpv.gv, lpv.albedo
//                                                              -> lpv.bounces.* (bounces 2..N)
//   lpv.sky.depth, lpv.sky (graphics, compute; Settings::sky_light) the frame's geometry
//                                                              -> lpv.sky
//   lpv.resolve          (compute) gbuffer.*, lpv.accum.*, lpv.gv, lpv.gv.offset,
//                        lpv.sky (with the sky light),
//                        lpv.bounces.* (with more bounces)
//                                                              -> lighting.indirect
//   lpv.glossy           (compute; Settings::glossy, after the resolve) gbuffer.*, lpv.accum.*,
//                        lpv.gv, lighting.indirect             -> lighting.indirect (+ glossy)
//   lpv.fog.source       (compute; Settings::fog) lpv.accum.*, lpv.rsm.depth
//                                                              -> lpv.fog.source
//   lpv.fog              (compute; add_fog, after the host's compose) frame.hdr, gbuffer.depth,
//                        lpv.fog.source                        -> frame.hdr (fogged)
//
// Volumes: the cascades side by side along X (N * cascades x N x N); one RGBA image per colour
// channel holds the 4 SH coefficients, a fourth the emitter mask (see
// shaders/include/lpv/frame.glsl and lpv_math.h).
//
// Registry stages (for the default instance; another's start with its Instance::stage):
//   gi               the paper's four pairings (compute-gather, ...), rsm to resolve;
//   gi.injection     compute | graphics;
//   gi.propagation   compute-gather | compute-scatter | compute-scatter-slots | graphics-gather |
//                    graphics-scatter;
//   gi.sky           on (lpv.sky.depth and lpv.sky, before the resolve) | off (nothing): the
//                    resolve reads lpv.sky when Settings::sky_light is on.
//   gi.glossy        on (lpv.glossy, after the resolve) | off (nothing).
// A host that does not use the registry calls LpvModule::add(graph, inputs) instead.
//
// Stateless frames: add() (and set_frame() before a registry build) captures the settings and the
// frame's inputs by value into the nodes it sets up, so that graphs built for two views and
// recorded later each render their own view.
#include <array>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/frame/gbuffer.hpp"
#include "engine/frame/geometry.hpp"
#include "engine/module/registry.hpp"
#include "engine/scene/camera.hpp"
#include "engine/scene/gpu_scene.hpp"
#include "engine/vk/resources.hpp"
#include "engine/vk/shaders.hpp"
#include "lpv/cascades.hpp"
#include "lpv/emitters.hpp"
#include "lpv/settings.hpp"
#include "lpv/uniforms.hpp"

namespace lpv {

inline constexpr const char* kDefaultInstance = "lpv";
// The brightest sky FrameInputs::sky_radiance may have, W/(m^2 sr): an open floor under it gets
// the brightest sun's irradiance (eng::scene::kMaxIrradiance, pi times this), which the 16-bit
// float frame holds.
inline constexpr float kMaxSkyRadiance = eng::scene::kMaxIrradiance / 3.14159265f;

// The node and blackboard names of one GI instance: "<instance>.rsm", "<instance>.rsm.flux", ...
struct Names {
    explicit Names(std::string_view instance = kDefaultInstance);
    std::string instance;
    // The RSM as rendered (rsm_render_size texels per tile, a tile per distinct cascade view:
    // lpv::assign_rsm_tiles): flux, normal, depth.
    std::string rsm_flux, rsm_normal, rsm_depth;
    std::string rsm_transmitted;  // what translucent sheets pass (Settings::translucency)
    // The VPLs the injection reads, rsm_size per axis per cascade in rsm_vpl_slots rows of
    // blocks: lpv.rsm.vpls's merge of the rendered texels (the rendered images themselves at
    // Settings::rsm_supersample 1). Flux (alpha: the VPL's offset from its block's centre along
    // U, in VPL texels), normal (alpha: along V), depth (R32), transmitted flux;
    // shaders/lpv/rsm_vpls.comp.
    std::string vpl_flux, vpl_normal, vpl_depth, vpl_transmitted;
    // The four volumes of a light volume: R, G, B coefficients and the emitter mask (lpv_math.h).
    std::array<std::string, 4> injected;
    std::string gv;
    // Where each face's blockers lie (lpv_math.h, face_offset): the resolve's occlusion-aware
    // interpolation reads it with the GV.
    std::string gv_offset;
    std::array<std::string, 4> accum;
    // Settings::bounces > 1: the accumulated light of the bounces after the first, apart from
    // it, so that the resolve masks each with its own emitters (lpv_math.h, masked_irradiance).
    std::array<std::string, 4> bounces;
    // Settings::floor_volumes: the accumulated light of every emitter but those facing up, which
    // the floors read (the "<instance>.floor" propagation's accumulation).
    std::array<std::string, 4> floor;
    std::string sky;  // the sky light's volume (Settings::sky_light)
    // The fog's march source (Settings::fog): the accumulated light's DC coefficients and the
    // sun's visibility from every cell.
    std::string fog_source;
    // "<instance>.<what>": node names ("rsm", "inject.compute") and internal resources.
    std::string operator()(std::string_view what) const;
};

// The blackboard names an instance reads its G-buffer from and writes its indirect light to.
// Defaults: the frame contract (engine/frame/gbuffer.hpp), whose formats the G-buffer must have
// (a mismatch is an error naming the image, its format and the contract's).
struct Bindings {
    std::string albedo = eng::frame::kAlbedo;
    std::string normal = eng::frame::kNormal;
    std::string depth = eng::frame::kDepth;
    std::string indirect = eng::frame::kIndirect;
    // The composed HDR frame that the fog (Settings::fog) attenuates and adds its light to, in
    // eng::frame::kHdrFormat; replaced on the blackboard by the fogged one.
    std::string frame = "frame.hdr";
};

// One GI instance: a name that prefixes its nodes and resources, the prefix of its registry
// stages, and its G-buffer bindings. Two instances (two views) share one graph and one registry
// when their names, stages and indirect outputs differ.
struct Instance {
    std::string name = kDefaultInstance;
    std::string stage = "gi";
    Bindings bindings;
};

// How the G-buffer's depth maps distance: Standard is 0 at the near plane and 1 at the far plane
// with 1 where nothing was drawn (the frame contract); Reversed is 1 at the near plane and 0 at
// the far plane with 0 where nothing was drawn (reversed-Z). The camera's inverse view-projection
// must be the one that wrote the depth either way.
enum class DepthConvention { Standard, Reversed };

struct FrameInputs {
    // The geometry the RSM and the geometry volume draw: the engine's scene, or the host's own
    // meshes (engine/frame/geometry.hpp). One of the two (or explicit cascades with no geometry:
    // then the RSM and the voxelization cannot be built; tests inject their own volumes).
    const eng::scene::GpuScene* scene = nullptr;
    std::optional<eng::frame::Geometry> geometry;
    // Emissive surfaces that light the scene through the GI (lpv/emitters.hpp), sampled into
    // points at half each cascade's cell and injected into it beside the RSM's VPLs.
    // Null: with an engine scene, its emissive materials (scene_emitters); with host geometry,
    // none. Shared, not copied: the module keeps its points while the pointer and a non-zero
    // Emitters::version stay the same.
    std::shared_ptr<const Emitters> emitters;
    eng::scene::CameraMatrices camera;
    eng::scene::DirectionalLight sun;
    // Radiance of a uniform sky, W/(m^2 sr) per channel: what Settings::sky_light lights with.
    // Read by the resolve only: changing it rebuilds nothing. At most kMaxSkyRadiance.
    glm::vec3 sky_radiance{0.0f};
    VkExtent2D resolution{0, 0};  // of the G-buffer
    // Cascade placement; empty: centred on the camera (tests place them explicitly).
    std::vector<CascadeGrid> cascades;
    DepthConvention depth = DepthConvention::Standard;
    // Build the volumes this frame even where Settings::reuse could keep the last ones (a frame
    // that reads the RSM or the injected volumes, which a reusing frame does not make).
    bool rebuild = false;
};

// The module's SPIR-V (shaders/lpv/), embedded in it; the module's constructor registers it.
std::span<const eng::vk::EmbeddedShader> embedded_shaders();

// What the module's nodes need from the device, readable before any device exists: for one
// injection and propagator (the compute ones need no geometry shader), or for all of them (a host
// that switches at run time).
eng::vk::DeviceRequirements device_requirements(Injection injection, Propagator propagator);
eng::vk::DeviceRequirements device_requirements();

struct Frame;          // the captured state of one frame (src/frame.hpp)
struct EmitterBuffer;  // a frame's emitter points on the GPU (src/frame.hpp)

class LpvModule final : public eng::mod::Module {
public:
    explicit LpvModule(eng::vk::Context& context, Instance instance = {});
    ~LpvModule() override;

    std::string_view name() const override { return instance_.name; }
    // What every configuration needs (the compute paths); a graphics injection or propagator
    // checks its extra needs when it is set up, by name.
    eng::vk::DeviceRequirements requirements() const override;
    void register_nodes(eng::mod::Registry& registry) override;

    // The whole GI for one frame, without a registry: captures `settings` and `inputs`, adds the
    // RSM, voxelization, settings.injection, settings.propagator and the resolve, and returns the
    // indirect light (also on the blackboard under bindings.indirect). The G-buffer images must be
    // on the graph's blackboard under the instance's bindings.
    eng::rg::ImageHandle add(eng::rg::RenderGraph& graph, const FrameInputs& inputs);

    // Fog (Settings::fog > 0): after the host composed the frame under Bindings::frame and before
    // it tone-maps it, attenuates it along every view ray and adds the light the fog scatters
    // towards the camera (lpv.fog; the frame set up by the last add() or set_frame()). Nothing
    // when the fog is off.
    void add_fog(eng::rg::RenderGraph& graph);

    // For registry builds: captures `settings` and `inputs` for the nodes set up after it (until
    // the next call). Validates both.
    void set_frame(const FrameInputs& inputs);

    Settings settings;

    // Whether the last add() resolved from the kept volumes (Settings::reuse) instead of
    // building any of them. Reuse assumes the graphs are recorded in the order add() built them:
    // the frame that keeps the volumes before those that read them.
    bool last_frame_reused() const { return last_built_.empty(); }
    // The cascades the last add() built, in order: all of them without reuse, those that moved
    // since the kept volumes were built when only the cascades' placement changed, none when it
    // reused them all.
    const std::vector<uint32_t>& last_frame_built() const { return last_built_; }

    const Instance& instance() const { return instance_; }
    const Names& names() const { return names_; }
    // Of the last set_frame()/add():
    const std::vector<CascadeGrid>& cascades() const;
    const Uniforms& uniforms() const;
    VkFormat volume_format() const;
    // Float atomics are used by compute injection, voxelization and scatter (Settings::atomics).
    bool float_atomics() const;
    // The fixed-point scale of the integer-atomics path for this frame.
    float fixed_point_scale() const;
    // The RSM flux and the volumes are stored relative to the sun's largest colour channel of
    // colour x irradiance (W/m^2), so that their 16-bit floats hold the same numbers for 1 W/m^2
    // and 1e5 W/m^2; the resolve multiplies it back. Multiply a read-back volume or RSM flux by
    // this for watts. 1 when the sun is black. With emitters (FrameInputs::emitters) it is at
    // least pi times their peak radiance, the irradiance under an emitter as wide as the sky.
    float volume_scale() const;
    // The emitters' points of the last frame that cascade `cascade` injects (flux in W, before
    // the volume scale; empty: none), sampled at half its cell, and the spacing they were
    // sampled at (wider where there would have been more than kMaxEmitterPoints; 0: none).
    const std::vector<Vpl>& emitter_points(uint32_t cascade) const;
    float emitter_spacing(uint32_t cascade) const;

private:
    using FramePtr = std::shared_ptr<const Frame>;
    const Frame& last_frame() const;
    FramePtr frame_for_setup(std::string_view node) const;

    void add_rsm(eng::rg::RenderGraph& graph, const FramePtr& f);
    // lpv.rsm.vpls: the rendered RSM merged into the injection's VPLs (Names::vpl_flux), or the
    // rendered images named as them where nothing is merged; part of the injection's nodes.
    void add_rsm_vpls(eng::rg::RenderGraph& graph, const FramePtr& f);
    void add_voxelize(eng::rg::RenderGraph& graph, const FramePtr& f);
    void add_inject_compute(eng::rg::RenderGraph& graph, const FramePtr& f);
    void add_inject_graphics(eng::rg::RenderGraph& graph, const FramePtr& f);
    void add_propagate_compute_gather(eng::rg::RenderGraph& graph, const FramePtr& f);
    void add_propagate_compute_scatter(eng::rg::RenderGraph& graph, const FramePtr& f, bool slots);
    void add_propagate_graphics_gather(eng::rg::RenderGraph& graph, const FramePtr& f);
    void add_propagate_graphics_scatter(eng::rg::RenderGraph& graph, const FramePtr& f);
    // The VPLs' merge (add_rsm_vpls) and their injection (add_vpl_injection).
    void add_injection(eng::rg::RenderGraph& graph, const FramePtr& f, Injection injection);
    void add_vpl_injection(eng::rg::RenderGraph& graph, const FramePtr& f, Injection injection);
    void add_propagation(eng::rg::RenderGraph& graph, const FramePtr& f, Propagator propagator);
    void add_sky(eng::rg::RenderGraph& graph, const FramePtr& f);
    // lpv.fog.source (Settings::fog), with the volumes.
    void add_fog_volumes(eng::rg::RenderGraph& graph, const FramePtr& f);
    void add_resolve(eng::rg::RenderGraph& graph, const FramePtr& f);
    void add_glossy(eng::rg::RenderGraph& graph, const FramePtr& f);
    void add_bounces(eng::rg::RenderGraph& graph, const FramePtr& f);
    // Settings::floor_volumes (node_floor.cpp): the frame of the floors' volumes, whose
    // injection (add_vpl_injection) leaves out the emitters facing up; their propagation into
    // Names::floor; and the images the resolve reads, the whole light and the floors' side by
    // side along X (their blackboard names).
    static Names floor_names(const Names& frame);  // the frame's VPLs and GV, its own volumes
    static FramePtr floor_frame(const FramePtr& f);
    void add_floor_propagation(eng::rg::RenderGraph& graph, const FramePtr& f,
                               Propagator propagator);
    std::array<std::string, 4> add_floor_combine(eng::rg::RenderGraph& graph, const FramePtr& f);
    // A graphics node on a device without what it needs: a named error.
    void require_features(const std::string& node,
                          std::initializer_list<eng::vk::Feature> features) const;
    // Settings::reuse: the cascades the frame must build (the others resolve from the kept
    // volumes); the copy of the built ones into the kept volumes after their propagation; the
    // kept volumes' import as the frame's accumulation.
    std::vector<uint32_t> cascades_to_build(const Frame& f, const FrameInputs& inputs) const;
    void keep_volumes(eng::rg::RenderGraph& graph, const Frame& full, const Frame& built,
                      const std::vector<uint32_t>& cascades, const FrameInputs& inputs);
    void import_kept(eng::rg::RenderGraph& graph, const Frame& f);
    // Kept volume i in this graph (imported on first use).
    eng::rg::ImageHandle kept_image(eng::rg::RenderGraph& graph, const Frame& f, size_t i) const;

    // The emitters' points for these inputs, cascade c's at spacings[c]: the last ones where
    // the source (the scene or the host's Emitters), its version and the spacings are the
    // same; null: none.
    std::shared_ptr<const EmitterBuffer> emitter_buffer(const FrameInputs& inputs,
                                                        const std::vector<float>& spacings);

    eng::vk::Context& context_;
    Instance instance_;
    Names names_;
    FramePtr frame_;
    // The robust bounds of the engine scene they were computed for (a pass over its vertices).
    struct AutoCell {
        const eng::scene::GpuScene* scene = nullptr;
        eng::scene::Bounds robust;
    } auto_cell_;
    struct EmitterCache {
        // The engine scene, or the host's Emitters (held weakly: a new Emitters at a freed
        // one's address is not the same one).
        const eng::scene::GpuScene* scene = nullptr;
        std::weak_ptr<const Emitters> host;
        uint64_t version = 0;
        std::vector<float> spacings;  // asked for, per cascade
        std::shared_ptr<const EmitterBuffer> buffer;
    } emitters_;
    // The kept volumes and what they were built from: every cascade with the same settings,
    // sun and geometry, each at its own placement (a partial build updates those it built).
    struct Kept {
        bool valid = false;
        bool fresh = true;  // never written: its first import starts from UNDEFINED
        Settings settings;
        eng::scene::DirectionalLight sun;
        std::vector<CascadeGrid> cascades;
        std::vector<glm::vec4> voxel_grids;  // CascadeUniform::voxel_grid, per cascade
        std::vector<glm::vec4> sky_views;    // SkyUniforms::cascade, per cascade
        const eng::scene::GpuScene* scene = nullptr;
        uint64_t geometry_version = 0;
        std::weak_ptr<const Emitters> emitters;  // the host's (FrameInputs::emitters)
        uint64_t emitters_version = 0;
        eng::rg::ImageInfo info;
        // The accumulation's four volumes, then the sky light's where it is on.
        std::vector<std::unique_ptr<eng::vk::Image>> images;
    } kept_;
    std::vector<uint32_t> last_built_;
    eng::vk::Sampler point_;
    eng::vk::Sampler linear_;
};

}  // namespace lpv
