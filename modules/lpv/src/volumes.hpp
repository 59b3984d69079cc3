#pragma once
// Internal to the LPV module: the four volumes of one light volume on the blackboard.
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

}  // namespace lpv
