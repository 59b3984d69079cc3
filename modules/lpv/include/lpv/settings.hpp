#pragma once
// Settings of the LPV global illumination. Defaults are the paper's 4 cascades of 32^3 and 64^2
// VPLs per RSM cascade, with 16 propagations.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace lpv {

enum class VolumeFormat { Float16, Float32 };

// How a propagation step moves the light that crosses a face (lpv_math.h, LPV_PROPAGATION_*):
//  - Standard, the paper's: reprojected onto the face's normal;
//  - Pencil: kept as the pencil of directions that crossed the face, so that it travels on
//    instead of diffusing around its emitter (the default: measured against the truth kit,
//    tests/truth/README.md);
//  - DirectionPreserving, the paper's first extension: the collimated part of each cell's light
//    leaves as a bundle that keeps its exact direction (a beam through a doorway lands where the
//    geometry says), the rest takes the pencil step. Off by default: it makes the light from
//    cell-sized emitters too collimated (the kit's Cornell box: correlation 0.59 against 0.90).
enum class Propagation { Standard, Pencil, DirectionPreserving };

// How the RSM's VPLs get into the volumes: compute atomics, or points rendered with additive
// blending (the paper's graphics injection, which needs a geometry shader).
enum class Injection { Compute, Graphics };

// How the light propagates: every cell gathers from its 6 neighbours, or scatters into them;
// with compute shaders or with the graphics pipeline (layered passes: geometry shaders).
// ComputeScatterSlots scatters without atomics: each source writes its 6 contributions into
// slots of its own, and a second pass sums each cell's 6 incoming slots.
enum class Propagator {
    ComputeGather,
    ComputeScatter,
    ComputeScatterSlots,
    GraphicsGather,
    GraphicsScatter
};

// The resolution lpv.resolve (and lpv.glossy and lpv.fog with it) evaluates the volumes at:
// every pixel, or the top-left pixel of every 2x2 block, with an upsampling pass that
// interpolates along surfaces (normal- and depth-aware; shaders/lpv/resolve_upsample.comp) and
// applies the albedo at full resolution.
// Half is the default: the truth kit scores the same to 0.001 (tests/truth/README.md), the
// image differs from Full by under 3 % of its bright values at 99 % of the pixels at 640x360
// (at edges and creases), and the resolve costs 0.77x on lavapipe (more on a GPU, where the
// volume fetches dominate).
enum class Resolve { Full, Half };

// The adds of compute injection, voxelization and compute scatter: float atomics
// (shaderBufferFloat32AtomicAdd), or fixed point with integer atomics. Auto: float where the
// device has them; Float: an error where it does not.
enum class Atomics { Auto, Float, FixedPoint };

struct Settings {
    uint32_t cascades = 4;
    uint32_t grid = 32;  // cells per axis of every cascade
    // 16, not the paper's 8: light moves one cell per step, and the truth kit's indirect light
    // needs 16 to cross a scene's smallest extent and back (tests/truth/README.md).
    uint32_t propagations = 16;
    uint32_t rsm_size = 64;  // VPLs per axis per cascade
    // RSM texels per VPL along each axis: lpv.rsm renders each cascade's tile at
    // rsm_size x rsm_supersample texels (rsm_render_size) and lpv.rsm.vpls merges every block of
    // rsm_supersample^2 of them into one VPL per cell their light goes into, carrying their
    // summed flux (up to rsm_vpl_slots per block). The flux a sunlit area sends is then resolved
    // at the finer texel: a 0.3 m patch of sun is six texels of a 64^2 RSM in the kit's Cornell
    // box, and which six moved its indirect energy by 0.75-0.93x of the truth with the texel
    // grid's phase; merged from 256^2, 0.89-0.92x at every RSM size (tests/truth/README.md).
    // The merge also fades the texels of faces the sun grazes into their block's others
    // (lpv_math.h, rsm_grazing_weight); at 1 the rendered texels are the VPLs, unfaded.
    // 0: the smallest factor that renders at least kRsmAutoRenderSize texels per tile (1 from
    // 256^2 VPLs).
    uint32_t rsm_supersample = 0;
    float cell_size = 0.0f;  // finest cascade's cell (metres); 0: from the scene's size
    float intensity = 1.0f;  // scales the indirect light (1 = physically based units)
    // Kaplanyan's light-bleeding damping at resolve. Off by default: the geometry volume's face
    // coverage and the resolve's plane test stop the leaks it was for, and it darkened surfaces
    // next to bright ones (measured on the truth kit: the plaza's correlation 0.85 with it,
    // 0.93 without).
    bool damping = false;
    Propagation propagation = Propagation::Pencil;
    // The resolve leaves out light from emitters that face the receiver's way (lpv_math.h,
    // masked_irradiance): no sunlit surface lights itself.
    bool emitter_mask = true;
    // Floors read light volumes of their own, which hold the light of every emitter but those
    // facing up (their normal's y over half its length), propagated like the others: a floor
    // beside a sunlit wall or block shares that wall's cells with its own sunlit patch, whose
    // mask, pointing up, took the wall's light away with the floor's own. A receiver within 45
    // degrees of up reads them instead of the whole light (lpv_math.h, is_floor); every other
    // surface reads all the light. Costs a second injection and propagation when the volumes
    // are built, and a copy of both sets into the images the resolve reads (one fetch per
    // volume and pixel, as without them). Measured on the truth kit (tests/truth/README.md):
    // the shared Cornell box's sunlit pixels 0.67 -> 0.83 of their truth, the courtyard's
    // floor 0.26 -> 0.6 and no row out of its band.
    bool floor_volumes = true;
    bool occlusion = true;  // geometry volume blocks propagation
    Resolve resolve = Resolve::Half;
    VolumeFormat format = VolumeFormat::Float16;
    // Chosen independently: any injection feeds any propagation (both write the same volumes).
    Injection injection = Injection::Compute;
    Propagator propagator = Propagator::ComputeGather;
    Atomics atomics = Atomics::Auto;
    // Fixed point: the most flux one cascade can hold, in the volumes' units (relative to the sun,
    // LpvModule::volume_scale); 0: what the sun can put into its RSM.
    float max_flux = 0.0f;
    // GI updated only when needed (LpvModule::add): the volumes are kept between frames, and a
    // frame whose settings, sun and geometry are those they were built with builds only the
    // cascades whose placement changed (RSM, voxelization, injection and propagation of those
    // alone; the others resolve from their kept volumes, bit-identical to a rebuild). Camera-only
    // frames within a cell of the finest cascade build nothing; a camera walking on builds the
    // finest cascade every cell and a coarser one every 2^k cells.
    bool reuse = true;
    // Light from a uniform sky (FrameInputs::sky_radiance), the paper's second extension done as
    // a volume beside the LPV: per cell, what a sky of radiance 1 sends its centre through the
    // scene, seen along 32 directions over the hemisphere (lpv.sky: depth views from the sky,
    // then a visibility pass; shaders/include/lpv/sky.glsl); the resolve adds it to the
    // bounce light. Off by default: its nodes are then not built and the resolve reads nothing
    // more. Built and reused with the volumes (it depends on the geometry and the cascades, not
    // on the sky's radiance).
    bool sky_light = false;
    // Fog: a homogeneous medium of this extinction coefficient (1/m; 0: none) that scatters
    // all it takes out (albedo 1), evenly in every direction, lit by the sun (through a
    // visibility from every cell, from the RSM's depth, in lpv.fog.source) and by the LPV's light.
    // lpv.fog marches every pixel's view ray through the cascades (at the resolve's resolution: at
    // half, one pixel of every 2x2 block, every pixel with its own attenuation) and attenuates the
    // composed frame (LpvModule::add_fog, after the host's compose). Off by default.
    float fog = 0.0f;
    // Glossy reflections: every pixel whose roughness is under 1 (the G-buffer's) reflects the
    // LPV's light seen along its reflected view ray, marched through the cascades and stopped by
    // the geometry volume (lpv.glossy, after the resolve; shaders/lpv/glossy.comp), weighted by
    // Fresnel (metallic: the base colour). Off by default; on, the geometry volume is kept with
    // the volumes for the march.
    bool glossy = false;
    // Translucency, the paper's third extension: a translucent sheet (scene::Material::
    // transmission, glTF KHR_materials_diffuse_transmission) passes that share of the sunlight
    // it receives, tinted by its transmission colour, to its other side: the RSM records it
    // (lpv.rsm.transmitted) and the injection adds a second VPL per texel there, facing away
    // from the sun, in every injection variant. The geometry volume still treats the sheet as
    // opaque to the light propagating in the volumes. Off by default: the sheets reflect what
    // they do not pass and the rest is lost.
    bool translucency = false;
    // Diffuse bounces of the sunlight: 1 is the method's single bounce (the RSM's VPLs). Each
    // more re-injects the light that the previous bounce's propagation brought to the geometry
    // volume's covered faces, reflected with the covering surfaces' albedo (from the
    // voxelization, lpv.albedo), as VPLs facing back from those faces (lpv.bounce<k>:
    // shaders/lpv/bounce.comp) and propagates it again with the frame's propagator; the later
    // bounces' light adds up in volumes of their own (Names::bounces), which the resolve reads
    // with their own emitter mask. Costs a propagation per bounce when the volumes are built.
    uint32_t bounces = 1;

    bool operator==(const Settings&) const = default;
};

// The widest row of RSM tiles (cascades x rendered texels per tile) that validate() accepts.
inline constexpr uint32_t kMaxRsmRowTexels = 8192;

// Settings::rsm_supersample = 0 renders at least this many RSM texels per axis per cascade.
inline constexpr uint32_t kRsmAutoRenderSize = 256;

// The RSM texels per VPL per axis that lpv.rsm renders with (Settings::rsm_supersample, 0
// resolved), and the tile size it renders at (rsm_size times that).
uint32_t rsm_supersample(const Settings& s);
uint32_t rsm_render_size(const Settings& s);

// The VPLs per block of rendered texels that lpv.rsm.vpls keeps apart, one per cell they go
// into (at most lpv_math.h's LPV_VPL_MAX_SLOTS), where the texels are merged; 1 where the
// rendered RSM is the VPLs. The VPL images have this many rows of rsm_size per cascade.
uint32_t rsm_vpl_slots(const Settings& s);

// The most a flux-compensated propagation step can multiply a volume's total flux by (the 30-face
// quadrature's error; measured bound with margin, tests/lpv/propagation_test.cpp).
inline constexpr float kStepGrowth = 1.03f;

// Names as the registry's stages and the sample app's options spell them: "compute",
// "graphics"; "compute-gather", "compute-scatter", "compute-scatter-slots", "graphics-gather",
// "graphics-scatter"; "auto", "float", "fixed-point".
const char* to_string(Injection injection);
const char* to_string(Propagator propagator);
const char* to_string(Atomics atomics);
// Throw eng::Error listing the valid names.
Injection parse_injection(std::string_view name);
Propagator parse_propagator(std::string_view name);
Atomics parse_atomics(std::string_view name);
const std::vector<Injection>& all_injections();
const std::vector<Propagator>& all_propagators();

// The paper's pairings of injection and propagation, the variants of the registry's stage "gi":
// compute-gather, compute-scatter (compute injection), graphics-gather, graphics-scatter
// (graphics injection).
const std::vector<std::string>& variant_names();
// Sets injection and propagator from a pairing's name (throws listing them).
void apply_variant(Settings& settings, std::string_view variant);
// The pairing's name, or "<injection> injection + <propagator>" for any other combination.
std::string variant_name(const Settings& settings);

// Throws eng::Error naming the setting and the valid range.
void validate(const Settings& settings);

// Whether two settings build the same volumes: they differ at most in what only the resolve
// reads (intensity, damping, emitter mask, resolve resolution, the fog's density) and in `reuse`.
// GI updated only when needed keeps its volumes across such a change.
bool same_volumes(const Settings& a, const Settings& b);

}  // namespace lpv
