#pragma once
// C++ view of the LPV maths shared with the shaders. shaders/include/lpv/lpv_math.h is the one
// source of truth for the SH constants, the 30-face propagation table and the propagation factor:
// GLSL includes it as is, C++ includes it here, inside a namespace that brings GLM's GLSL-like
// types and functions into scope, so the CPU reference and the GPU passes cannot drift apart.
// LPV_FN marks every function of the header: `inline` here (header-only, one definition across
// translation units), empty in GLSL.
#include "engine/util/glm.hpp"

#define LPV_FN inline

namespace lpv::shared {
using namespace glm;
#include "lpv/lpv_math.h"
}  // namespace lpv::shared

#undef LPV_FN
