#pragma once
// Internal to the LPV module: the four volumes of one light volume on the blackboard.
#include "lpv/lpv_module.hpp"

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
                                const char* const names[kVolumeImages]) {
    Volume v;
    for (int i = 0; i < kVolumeImages; ++i) v.c[i] = bb.image(names[i]);
    return v;
}

inline void publish_accum(eng::rg::Blackboard& bb, const Volume& v) {
    for (int i = 0; i < kVolumeImages; ++i) bb.put(names::kAccum[i], v.c[i]);
}

// With no propagation the accumulation is the injected light: publishes it and returns true, so
// that a propagation node adds nothing.
inline bool nothing_to_propagate(eng::rg::Blackboard& bb, uint32_t propagations) {
    if (propagations > 0) return false;
    publish_accum(bb, blackboard_volume(bb, names::kInjected));
    return true;
}

}  // namespace lpv
