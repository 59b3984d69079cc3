#pragma once
// GLM as the engine's public headers use it. The library does not force GLM options on whoever
// includes these headers (its projections call the explicit right-handed, depth-0..1 functions),
// but struct layouts must agree between the library and its host: the uniform blocks, vertices
// and matrices in the headers are laid out for GLM's default, packed types. A host compiled with
// GLM_FORCE_DEFAULT_ALIGNED_GENTYPES (or anything else that changes them) would read other
// offsets than the library writes, so that is refused here, at compile time.
#include <glm/glm.hpp>

static_assert(sizeof(glm::vec3) == 12 && alignof(glm::vec3) == 4 && sizeof(glm::vec4) == 16 &&
                  alignof(glm::vec4) == 4 && sizeof(glm::mat4) == 64,
              "lpv: GLM's vector types must have their default packed layout (do not define "
              "GLM_FORCE_DEFAULT_ALIGNED_GENTYPES or GLM_FORCE_AVX* where lpv headers are used)");
