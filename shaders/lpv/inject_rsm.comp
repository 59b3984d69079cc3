#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_atomic_float : enable
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Compute injection: one thread per RSM texel. Its VPL (lpv/inject_point.glsl: the cell
// containing p + s/2 n, coefficients sh_cos(n) F / pi and the emitter mask (n L, L), L its
// luminance flux, lpv_math.h), and with LPV_TRANSLUCENCY the VPL of what a translucent sheet
// passes to its other side, go into the volume's buffer with atomic adds (float atomics, or
// fixed point with the INTEGER_ATOMICS variant); with LPV_EMISSION the threads go on to the
// emitters' points. The geometry volume comes from voxelize.frag, not from the RSM.

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D rsm_flux;
layout(binding = 2) uniform sampler2D rsm_normal;
layout(binding = 3) uniform sampler2D rsm_depth;
#ifdef INTEGER_ATOMICS
layout(binding = 4, std430) buffer Sh { int sh[]; };
#else
layout(binding = 4, std430) buffer Sh { float sh[]; };
#endif
#ifdef LPV_TRANSLUCENCY
layout(binding = 5) uniform sampler2D rsm_transmitted;
#endif
#ifdef LPV_EMISSION
layout(binding = 6, std430) readonly buffer Emitters { vec4 emitters[]; };
#endif
void add(int at, float value) {
#ifdef INTEGER_ATOMICS
    atomicAdd(sh[at], int(round(value * lpv.params.w)));
#else
    atomicAdd(sh[at], value);
#endif
}

#include "lpv/inject_point.glsl"

void main() {
    int rsm = int(lpv.dims.z);
    ivec2 t = ivec2(gl_GlobalInvocationID.xy);
    if (t.x >= rsm * lpv_cascades() || t.y >= rsm) return;
    int texels = rsm * rsm * lpv_cascades();
    // The texel's point, then (translucency) its other side's, then (emission) emitter points.
    for (int index = t.x + rsm * lpv_cascades() * t.y; index < lpv_inject_points();
         index += texels) {
        InjectedPoint point;
        if (!lpv_inject_point(index, point)) continue;
        int base = lpv_index(lpv_cascade_of(point.texel), lpv_cell_of(point.texel)) *
                   LPV_CELL_FLOATS;
        for (int k = 0; k < 4; ++k) {
            add(base + k, point.r[k]);
            add(base + 4 + k, point.g[k]);
            add(base + 8 + k, point.b[k]);
            add(base + 12 + k, point.m[k]);
        }
    }
}
