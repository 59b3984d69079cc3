#pragma once
// Internal to the LPV module: the three channel volumes of one light volume on the blackboard.
#include "lpv/lpv_module.hpp"

namespace lpv {

struct Volume {
    eng::rg::ImageHandle c[3];  // r, g, b
};

inline Volume blackboard_volume(const eng::rg::Blackboard& bb, const char* const names[3]) {
    return {{bb.image(names[0]), bb.image(names[1]), bb.image(names[2])}};
}

inline void publish_accum(eng::rg::Blackboard& bb, const Volume& v) {
    for (int i = 0; i < 3; ++i) bb.put(names::kAccum[i], v.c[i]);
}

// With no propagation the accumulation is the injected light: publishes it and returns true, so
// that a propagation node adds nothing.
inline bool nothing_to_propagate(eng::rg::Blackboard& bb, uint32_t propagations) {
    if (propagations > 0) return false;
    publish_accum(bb, blackboard_volume(bb, names::kInjected));
    return true;
}

}  // namespace lpv
