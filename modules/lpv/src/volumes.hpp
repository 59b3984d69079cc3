#pragma once
// Internal to the LPV module: the four volumes of one light volume on the blackboard, and the
// passes of the nodes that run at the resolve's resolution.
#include <span>
#include <string>

#include "engine/graph/node_context.hpp"
#include "frame.hpp"

namespace lpv {

// R, G, B coefficients and the emitter mask.
inline constexpr int kVolumeImages = 4;
inline constexpr const char* kVolumeSuffix = "rgbm";

// Floats per cell in the compute paths' buffers (LPV_CELL_FLOATS in frame.glsl) and in the
// voxelization's coverage buffer (LPV_GV_FLOATS).
inline constexpr VkDeviceSize kCellFloats = 16;
inline constexpr VkDeviceSize kGvFloats = 4;

struct Volume {
    eng::rg::ImageHandle c[kVolumeImages];
};

inline Volume blackboard_volume(const eng::rg::Blackboard& bb,
                                const std::array<std::string, kVolumeImages>& names) {
    Volume v;
    for (int i = 0; i < kVolumeImages; ++i) v.c[i] = bb.image(names[size_t(i)]);
    return v;
}

inline void publish_accum(eng::rg::Blackboard& bb, const Names& names, const Volume& v) {
    for (int i = 0; i < kVolumeImages; ++i) bb.put(names.accum[size_t(i)], v.c[i]);
}

// With no propagation the accumulation is the injected light: publishes it and returns true, so
// that a propagation node adds nothing.
inline bool nothing_to_propagate(eng::rg::Blackboard& bb, const Names& names,
                                 uint32_t propagations) {
    if (propagations > 0) return false;
    publish_accum(bb, names, blackboard_volume(bb, names.injected));
    return true;
}

// The resolve's and the glossy reflections' passes at Settings::resolve's resolution: `shader`
// bound with `bindings` at every pixel of `size`, or at one of every 2x2 block and then
// `upsample` (a build of resolve_upsample.comp) reading its samples into `out`, one invocation
// per block too.
struct HalfResolution {
    std::string upsample;
    eng::rg::ImageHandle albedo, normal, depth, samples, out;
};
inline void record_at_resolution(eng::rg::NodeContext& ctx, VkExtent2D size, bool half,
                                 const std::string& shader,
                                 std::span<const eng::rg::Binding> bindings,
                                 const eng::rg::UniformSlice& uniforms, VkSampler point,
                                 const HalfResolution& h) {
    const uint32_t w = half ? (size.width + 1) / 2 : size.width;
    const uint32_t ht = half ? (size.height + 1) / 2 : size.height;
    ctx.begin_pass(0);
    ctx.bind(ctx.compute_pipeline(shader), bindings);
    ctx.dispatch_threads(w, ht);
    ctx.end_pass();
    if (!half) return;
    ctx.begin_pass(1);
    ctx.bind(ctx.compute_pipeline(h.upsample), {{0, uniforms},
                                                {1, h.albedo, point},
                                                {2, h.normal, point},
                                                {3, h.depth, point},
                                                {4, h.samples, point},
                                                {8, h.out}});
    ctx.dispatch_threads(w, ht);
    ctx.end_pass();
}

}  // namespace lpv
