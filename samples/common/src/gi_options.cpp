#include "samples/gi_options.hpp"

#include <algorithm>
#include <cstdio>
#include <initializer_list>
#include <string>
#include <utility>

#include "engine/util/error.hpp"
#include "lpv/cascades.hpp"

namespace samples {

namespace {

// The value of option `option` named `value` among `choices`; an error naming them otherwise.
template <typename E>
E one_of(const char* option, const std::string& value,
         std::initializer_list<std::pair<const char*, E>> choices) {
    std::string names;
    for (const auto& [name, e] : choices) {
        if (value == name) return e;
        names += names.empty() ? name : std::string(", ") + name;
    }
    eng::fail("{}: '{}' is not one of {}", option, value, names);
}

}  // namespace

void add_gi_options(Cli& cli, RenderSettings& r) {
    cli.section("Global illumination (Light Propagation Volumes)");
    cli.option("--gi", "on|off", "indirect light from the LPV [on]",
               [&](const std::string& v) { r.gi = Cli::to_bool("--gi", v); });
    cli.option("--variant", "NAME",
               "the paper's pairings of injection and propagator: compute-gather, "
               "compute-scatter, graphics-gather, graphics-scatter [compute-gather]",
               [&](const std::string& v) { lpv::apply_variant(r.lpv, v); });
    cli.option("--injection", "compute|graphics",
               "VPL injection on its own (graphics needs geometry shaders) [compute]",
               [&](const std::string& v) { r.lpv.injection = lpv::parse_injection(v); });
    cli.option("--propagator", "NAME",
               "propagation on its own: compute-gather, compute-scatter, compute-scatter-slots "
               "(no atomics), graphics-gather, graphics-scatter [compute-gather]",
               [&](const std::string& v) { r.lpv.propagator = lpv::parse_propagator(v); });
    cli.option("--cascades", "N", "LPV cascades, each twice the cell size of the last [4]",
               [&](const std::string& v) { r.lpv.cascades = Cli::to_uint("--cascades", v, 1, 8); });
    cli.option("--grid", "N", "cells per axis of every cascade [32]",
               [&](const std::string& v) { r.lpv.grid = Cli::to_uint("--grid", v, 4, 128); });
    cli.option("--propagations", "N", "propagation iterations [16]", [&](const std::string& v) {
        r.lpv.propagations = Cli::to_uint("--propagations", v, 0, 256);
    });
    cli.option("--rsm", "N", "RSM size per cascade: N^2 VPLs [64]",
               [&](const std::string& v) { r.lpv.rsm_size = Cli::to_uint("--rsm", v, 4, 2048); });
    cli.option("--rsm-supersample", "K|auto",
               "RSM texels per VPL along each axis: the RSM is rendered K times finer and merged "
               "into its VPLs cell by cell, so that the flux of sunlit areas is resolved finely "
               "[auto: at least 256^2 texels per cascade]",
               [&](const std::string& v) {
                   r.lpv.rsm_supersample =
                       v == "auto" ? 0u : Cli::to_uint("--rsm-supersample", v, 1, 16);
               });
    cli.option("--cell-size", "METRES", "finest cascade's cell [from the scene's size]",
               [&](const std::string& v) {
                   r.lpv.cell_size = Cli::to_float("--cell-size", v, 1e-4f, 1e4f);
               });
    cli.option("--gi-intensity", "X", "scales the indirect light [1]", [&](const std::string& v) {
        r.lpv.intensity = Cli::to_float("--gi-intensity", v, 0, 1e6f);
    });
    cli.option("--damping", "on|off", "light-bleeding damping at resolve [off]",
               [&](const std::string& v) { r.lpv.damping = Cli::to_bool("--damping", v); });
    cli.option("--propagation", "standard|pencil|direction-preserving",
               "how a step moves the light crossing a face: onto the face's normal (the "
               "paper's), as the pencil of directions that crossed it, or with its collimated "
               "part kept in its exact direction (the paper's first extension) [pencil]",
               [&](const std::string& v) {
                   r.lpv.propagation = one_of<lpv::Propagation>(
                       "--propagation", v,
                       {{"standard", lpv::Propagation::Standard},
                        {"pencil", lpv::Propagation::Pencil},
                        {"direction-preserving", lpv::Propagation::DirectionPreserving}});
               });
    cli.option(
        "--emitter-mask", "on|off",
        "leave out light from emitters facing the receiver's way (no self-lighting) [on]",
        [&](const std::string& v) { r.lpv.emitter_mask = Cli::to_bool("--emitter-mask", v); });
    cli.option(
        "--floor-volumes", "on|off",
        "floors read light volumes without the emitters that face up, so that a floor's "
        "own sunlit patch does not mask the light of the walls beside it [on]",
        [&](const std::string& v) { r.lpv.floor_volumes = Cli::to_bool("--floor-volumes", v); });
    cli.option("--reuse", "on|off",
               "GI updated only when needed: reuse the last volumes while the sun, the geometry, "
               "the settings that shape the volumes and the cascades' placement stay the same [on]",
               [&](const std::string& v) { r.lpv.reuse = Cli::to_bool("--reuse", v); });
    cli.option("--resolve", "full|half",
               "resolution of the indirect light's resolve: every pixel, or every 2x2 block "
               "interpolated along surfaces [half]",
               [&](const std::string& v) {
                   r.lpv.resolve = one_of<lpv::Resolve>(
                       "--resolve", v,
                       {{"full", lpv::Resolve::Full}, {"half", lpv::Resolve::Half}});
               });
    cli.option("--sky-light", "on|off",
               "light from a uniform sky: what every cell sees of it through the scene (the "
               "paper's second extension) [off]",
               [&](const std::string& v) { r.lpv.sky_light = Cli::to_bool("--sky-light", v); });
    cli.option("--sky-radiance", "R,G,B",
               "the sky's radiance in W/(m^2 sr) (with --sky-light on) [pale blue, 0.05x the "
               "sun's irradiance]",
               [&](const std::string& v) {
                   const std::vector<float> c = Cli::to_floats("--sky-radiance", v, 3);
                   for (const float x : c) {
                       if (!(x >= 0.0f && x <= lpv::kMaxSkyRadiance)) {
                           eng::fail(
                               "--sky-radiance {}: each channel must be in [0, {}] W/(m^2 sr) "
                               "(an open floor under that sky gets the brightest sun's "
                               "irradiance, which the 16-bit frame holds)",
                               v, lpv::kMaxSkyRadiance);
                       }
                   }
                   r.sky_radiance = glm::vec3(c[0], c[1], c[2]);
               });
    cli.option("--fog", "DENSITY",
               "homogeneous fog of this extinction per metre, lit by the sun and the LPV "
               "(0: none; 0.02 is a light haze over 50 m) [0]",
               [&](const std::string& v) { r.lpv.fog = Cli::to_float("--fog", v, 0.0f, 10.0f); });
    cli.option("--glossy", "on|off",
               "glossy reflections: the LPV's light along every glossy surface's reflected view "
               "ray (roughness under 1) [off]",
               [&](const std::string& v) { r.lpv.glossy = Cli::to_bool("--glossy", v); });
    cli.option(
        "--translucency", "on|off",
        "sunlight through translucent sheets (glTF KHR_materials_diffuse_transmission): "
        "a second VPL on their other side, in every injection (the paper's third "
        "extension) [off]",
        [&](const std::string& v) { r.lpv.translucency = Cli::to_bool("--translucency", v); });
    cli.option("--bounces", "N",
               "diffuse bounces of the sunlight, 1 to 4: each more re-injects the light the last "
               "one brought to the geometry and propagates it again [1]",
               [&](const std::string& v) { r.lpv.bounces = Cli::to_uint("--bounces", v, 1, 4); });
    cli.option("--occlusion", "on|off", "geometry volume blocks propagation [on]",
               [&](const std::string& v) { r.lpv.occlusion = Cli::to_bool("--occlusion", v); });
    cli.option("--volume-format", "f16|f32", "LPV volume storage [f16]", [&](const std::string& v) {
        r.lpv.format = one_of<lpv::VolumeFormat>(
            "--volume-format", v,
            {{"f16", lpv::VolumeFormat::Float16}, {"f32", lpv::VolumeFormat::Float32}});
    });
    cli.option("--atomics", "auto|float|fixed-point",
               "adds of compute injection, voxelization and scatter: float atomics where the "
               "device has them, or fixed point [auto]",
               [&](const std::string& v) { r.lpv.atomics = lpv::parse_atomics(v); });
}

void check_cell_size(const RenderSettings& render, const eng::scene::Scene& scene) {
    const float cell = render.lpv.cell_size;
    if (!(cell > 0.0f)) return;  // the scene's own
    const eng::scene::Bounds bounds = scene.bounds();
    const glm::vec3 size = bounds.size();
    const float across = std::max({size.x, size.y, size.z});
    if (cell * 2.0f > across) {
        eng::fail(
            "--cell-size {}: the scene is {:.3g} m across, under 2 cells, and the LPV cannot "
            "move light within it; choose at most {:.3g}, or leave the option out for the "
            "scene's own ({:.3g} m)",
            cell, across, 0.5f * across, lpv::auto_cell_size(bounds, lpv::robust_bounds(scene)));
    }
    const float coarsest = cell * float(1u << (render.lpv.cascades - 1)) * float(render.lpv.grid);
    if (coarsest < across) {
        std::fprintf(stderr,
                     "warning: --cell-size %g: the coarsest cascade is %.3g m wide around the "
                     "camera and the scene %.3g m across: what lies beyond it gets no indirect "
                     "light\n",
                     double(cell), double(coarsest), double(across));
    }
}

}  // namespace samples
