#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_atomic_float : enable
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Compute injection: one thread per block of lpv.rsm.vpl (its VPLs, one per cell the block's
// rendered texels go into). Each VPL (lpv/inject_point.glsl: the cell containing p + s/2 n,
// coefficients sh_cos(n) F / pi and the emitter mask (n L, L), L its luminance flux,
// lpv_math.h), and with LPV_TRANSLUCENCY the VPL of what a translucent sheet passes to its
// other side, go into the volume's buffer with atomic adds (float atomics, or fixed point with
// the INTEGER_ATOMICS variant); with LPV_EMISSION the threads go on to the emitters' points. The
// geometry volume comes from voxelize.frag, not from the RSM.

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

void inject(int index) {
    InjectedPoint point;
    if (!lpv_inject_point(index, point)) return;
    int base = lpv_index(lpv_cascade_of(point.texel), lpv_cell_of(point.texel)) * LPV_CELL_FLOATS;
    for (int k = 0; k < 4; ++k) {
        add(base + k, point.r[k]);
        add(base + 4 + k, point.g[k]);
        add(base + 8 + k, point.b[k]);
        add(base + 12 + k, point.m[k]);
    }
}

void main() {
    int rsm = int(lpv.dims.z);
    int width = rsm * lpv_cascades();
    ivec2 t = ivec2(gl_GlobalInvocationID.xy);
    if (t.x >= width || t.y >= rsm) return;
    // The block's VPLs slot by slot, up to the first empty one (rsm_vpls.comp fills a block's
    // slots in order, and most blocks fill a few of them), each with (translucency) its other
    // side's; then (emission) the emitters' points.
    int texels = width * lpv_vpl_rows();
    int slots = lpv_vpl_rows() / rsm;
    for (int m = 0; m < slots; ++m) {
        int index = t.x + width * (t.y + m * rsm);
        if (lpv_vpl_empty(index)) break;
        inject(index);
#ifdef LPV_TRANSLUCENCY
        inject(index + texels);
#endif
    }
    int threads = width * rsm;
    for (int index = lpv_rsm_points() + t.x + width * t.y; index < lpv_inject_points();
         index += threads) {
        inject(index);
    }
}
