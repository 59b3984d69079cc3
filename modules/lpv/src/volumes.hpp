#pragma once
// Internal to the LPV module: the four volumes of one light volume on the blackboard, and the
// passes of the nodes that run at the resolve's resolution.
#include <span>
#include <string>
#include <vector>

#include "engine/graph/node_context.hpp"
#include "frame.hpp"

namespace lpv {

// R, G, B coefficients and the emitter mask.
inline constexpr int kVolumeImages = 4;
inline constexpr const char* kVolumeSuffix = "rgbm";

// Floats per cell in the compute paths' buffers (LPV_CELL_FLOATS in frame.glsl) and in the
// voxelization's coverage buffer (LPV_GV_FLOATS: coverage and position sums; the albedo's
// with Settings::bounces).
inline constexpr VkDeviceSize kCellFloats = 16;
inline constexpr VkDeviceSize kGvFloats = 8;
inline constexpr VkDeviceSize kGvAlbedoFloats = 4;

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

// The passes of the nodes that run at Settings::resolve's resolution (lpv.resolve, lpv.glossy,
// lpv.fog): `shader` bound with `bindings` at every pixel of `size`, or at one of every 2x2
// block and then the second pass reading its samples, itself at every pixel or (per_block) one
// invocation per block.
struct SecondPass {
    std::string shader;
    std::vector<eng::rg::Binding> bindings;
    bool per_block = true;
};
inline void record_at_resolution(eng::rg::NodeContext& ctx, VkExtent2D size, bool half,
                                 const std::string& shader,
                                 std::span<const eng::rg::Binding> bindings,
                                 const SecondPass& second) {
    const uint32_t bw = (size.width + 1) / 2, bh = (size.height + 1) / 2;
    ctx.begin_pass(0);
    ctx.bind(ctx.compute_pipeline(shader), bindings);
    ctx.dispatch_threads(half ? bw : size.width, half ? bh : size.height);
    ctx.end_pass();
    if (!half) return;
    ctx.begin_pass(1);
    ctx.bind(ctx.compute_pipeline(second.shader), second.bindings);
    ctx.dispatch_threads(second.per_block ? bw : size.width, second.per_block ? bh : size.height);
    ctx.end_pass();
}

// The bindings of resolve_upsample.comp's builds (the resolve's and the glossy reflections').
// `out` is binding 8, what the build writes: the indirect layer, or the resolve's packed buffer
// (LPV_UPSAMPLE_PACKED).
inline std::vector<eng::rg::Binding> upsample_bindings(const eng::rg::UniformSlice& uniforms,
                                                       VkSampler point, eng::rg::ImageHandle albedo,
                                                       eng::rg::ImageHandle normal,
                                                       eng::rg::ImageHandle depth,
                                                       eng::rg::ImageHandle samples,
                                                       const eng::rg::Binding& out) {
    return {{0, uniforms},     {1, albedo, point}, {2, normal, point},
            {3, depth, point}, {4, samples},       out};
}

}  // namespace lpv
