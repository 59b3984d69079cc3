// Per-cell propagation logic of the graphics propagation shaders, written once: the GV at a face
// shared by two cells (gather fragment and scatter geometry shader) and the gather sum of one cell
// (gather fragment). Include after lpv/frame.glsl and lpv/lpv_math.h, having defined
//   vec4 gv_load(ivec3 texel)      the raw GV texel (texelFetch of a sampler, or imageLoad)
// and, for gather_cell (only compiled when LPV_GATHER is defined),
//   ShRgb src_load(ivec3 texel)    the previous iteration's three channels at a texel.
//
// The maths and summation order are those of shaders/lpv/propagate_gather.comp and
// propagate_scatter.comp, which keep their own copy reading with imageLoad (they could include
// this file): change them together.
#ifndef LPV_PROPAGATE_GLSL
#define LPV_PROPAGATE_GLSL

// A GV cell (on LPV cell corner `corner`) of cascade c; outside the cascade or empty: no blocker.
vec4 gv_fetch(int c, ivec3 corner) {
    return lpv_inside(corner) ? lpv_gv_value(gv_load(lpv_texel(c, corner))) : vec4(0.0);
}

// The GV at the centre of the face between dst and its source dst - d: the average of the four
// GV cells (on LPV cell corners) around it.
vec4 gv_at_face(int c, ivec3 dst, int i) {
    int axis = i / 2;
    ivec3 corner = dst;
    corner[axis] += (i % 2 == 0) ? 0 : 1;
    ivec3 a1 = ivec3(0), a2 = ivec3(0);
    a1[(axis + 1) % 3] = 1;
    a2[(axis + 2) % 3] = 1;
    return 0.25 * (gv_fetch(c, corner) + gv_fetch(c, corner + a1) + gv_fetch(c, corner + a2) +
                   gv_fetch(c, corner + a1 + a2));
}

#ifdef LPV_GATHER
// What cell `cell` of cascade c receives from its 6 neighbours in one iteration.
ShRgb gather_cell(int c, ivec3 cell) {
    bool occlusion = (lpv.dims.w & LPV_FLAG_OCCLUSION) != 0u;
    ShRgb sum;
    sum.r = vec4(0.0);
    sum.g = vec4(0.0);
    sum.b = vec4(0.0);
    for (int i = 0; i < LPV_NEIGHBOUR_COUNT; ++i) {
        ivec3 source = cell - neighbour_offset(i);
        if (!lpv_inside(source)) continue;
        ShRgb s = src_load(lpv_texel(c, source));
        vec4 face_gv = occlusion ? gv_at_face(c, cell, i) : vec4(0.0);
        ShRgb o = propagate_neighbour(i, s.r, s.g, s.b, face_gv);
        sum.r += o.r;
        sum.g += o.g;
        sum.b += o.b;
    }
    return sum;
}
#endif

#endif
