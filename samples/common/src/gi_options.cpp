#include "samples/gi_options.hpp"

#include "engine/util/error.hpp"

namespace samples {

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
    cli.option("--cell-size", "METRES", "finest cascade's cell [from the scene's size]",
               [&](const std::string& v) {
                   r.lpv.cell_size = Cli::to_float("--cell-size", v, 1e-4f, 1e4f);
               });
    cli.option("--gi-intensity", "X", "scales the indirect light [1]", [&](const std::string& v) {
        r.lpv.intensity = Cli::to_float("--gi-intensity", v, 0, 1e6f);
    });
    cli.option("--damping", "on|off", "light-bleeding damping at resolve [off]",
               [&](const std::string& v) { r.lpv.damping = Cli::to_bool("--damping", v); });
    cli.option("--propagation", "standard|direction-preserving",
               "how a step reprojects the light crossing a face: onto the face's normal (the "
               "paper's) or along the direction it crossed in [direction-preserving]",
               [&](const std::string& v) {
                   if (v == "standard")
                       r.lpv.propagation = lpv::Propagation::Standard;
                   else if (v == "direction-preserving")
                       r.lpv.propagation = lpv::Propagation::DirectionPreserving;
                   else
                       eng::fail("--propagation: '{}' is not standard or direction-preserving", v);
               });
    cli.option(
        "--emitter-mask", "on|off",
        "leave out light from emitters facing the receiver's way (no self-lighting) [on]",
        [&](const std::string& v) { r.lpv.emitter_mask = Cli::to_bool("--emitter-mask", v); });
    cli.option("--reuse", "on|off",
               "GI updated only when needed: reuse the last volumes while the sun, the geometry, "
               "the settings that shape the volumes and the cascades' placement stay the same [on]",
               [&](const std::string& v) { r.lpv.reuse = Cli::to_bool("--reuse", v); });
    cli.option("--resolve", "full|half",
               "resolution of the indirect light's resolve: every pixel, or every 2x2 block "
               "interpolated along surfaces [half]",
               [&](const std::string& v) {
                   if (v == "full")
                       r.lpv.resolve = lpv::Resolve::Full;
                   else if (v == "half")
                       r.lpv.resolve = lpv::Resolve::Half;
                   else
                       eng::fail("--resolve: '{}' is not full or half", v);
               });
    cli.option("--occlusion", "on|off", "geometry volume blocks propagation [on]",
               [&](const std::string& v) { r.lpv.occlusion = Cli::to_bool("--occlusion", v); });
    cli.option("--volume-format", "f16|f32", "LPV volume storage [f16]", [&](const std::string& v) {
        if (v == "f16")
            r.lpv.format = lpv::VolumeFormat::Float16;
        else if (v == "f32")
            r.lpv.format = lpv::VolumeFormat::Float32;
        else
            eng::fail("--volume-format: '{}' is not f16 or f32", v);
    });
    cli.option("--atomics", "auto|float|fixed-point",
               "adds of compute injection, voxelization and scatter: float atomics where the "
               "device has them, or fixed point [auto]",
               [&](const std::string& v) { r.lpv.atomics = lpv::parse_atomics(v); });
}

}  // namespace samples
