// Per-cell propagation logic of every propagation shader (compute gather and scatter, graphics
// gather fragment and scatter geometry shader), written once. Include after lpv/frame.glsl and
// lpv/lpv_math.h, having defined
//   vec4 gv_load(ivec3 texel)      the raw GV texel (texelFetch of a sampler, or imageLoad)
// and, for gather_cell (compiled when LPV_GATHER is defined),
//   ShRgb src_load(ivec3 texel)    the previous iteration's three channels at a texel.
//
// The maths is lpv_math.h's (propagate_neighbour, the CPU reference's), arranged for the GPU:
//  - a face between a cell and a neighbour is one of that cell's 6 faces, and its 4 GV corners
//    are among the cell's 8 corners: 8 GV fetches per cell instead of 4 per face;
//  - every reprojected VPL's normal is one of the 6 axis directions, whose cosine lobes
//    sh_cos(+-e) have 2 non-zero coefficients: sum the fluxes per axis direction and expand once
//    (18 scalars), instead of adding 30 lobes of 4 coefficients per channel.
// The constant face directions and solid angles fold away once the loops are unrolled.
#ifndef LPV_PROPAGATE_GLSL
#define LPV_PROPAGATE_GLSL

// A GV cell (on LPV cell corner `corner`) of cascade c; outside the cascade or empty: no blocker.
vec4 gv_fetch(int c, ivec3 corner) {
    return lpv_inside(corner) ? lpv_gv_value(gv_load(lpv_texel(c, corner))) : vec4(0.0);
}

// The 8 GV cells on the corners of `cell` (corner k at cell + (k & 1, k >> 1 & 1, k >> 2 & 1)).
struct CellCorners {
    vec4 gv[8];
};

CellCorners cell_corners(int c, ivec3 cell, bool occlusion) {
    CellCorners k;
    for (int i = 0; i < 8; ++i) {
        k.gv[i] = occlusion ? gv_fetch(c, cell + ivec3(i & 1, (i >> 1) & 1, (i >> 2) & 1)) : vec4(0.0);
    }
    return k;
}

// The GV at the centre of the face of `cell` on side `side` (a neighbour index: the face whose
// outward normal is neighbour_dir(side)): the average of its 4 corners.
vec4 face_gv(CellCorners k, int side) {
    int axis = side / 2;
    int at = (side % 2 == 0) ? 1 : 0;  // the +e face lies on corners with that axis bit set
    vec4 sum = vec4(0.0);
    for (int i = 0; i < 8; ++i) {
        if (((i >> axis) & 1) == at) sum += k.gv[i];
    }
    return 0.25 * sum;
}

// Index (0..5, neighbour convention +X -X +Y -Y +Z -Z) of an axis direction.
int axis_index(vec3 n) {
    if (n.x != 0.0) return n.x > 0.0 ? 0 : 1;
    if (n.y != 0.0) return n.y > 0.0 ? 2 : 3;
    return n.z > 0.0 ? 4 : 5;
}

// Fluxes of the reprojected VPLs, per axis normal and channel.
struct AxisFlux {
    vec3 f[6];
};

// Adds what source channels s send through neighbour i's 5 faces (visibility from gv, the GV at
// the face they cross into the destination).
void add_neighbour_flux(inout AxisFlux a, int i, vec4 r, vec4 g, vec4 b, vec4 gv) {
    for (int f = 0; f < LPV_FACE_COUNT; ++f) {
        vec3 w = face_dir(i, f);
        vec4 basis = sh_dir(w);
        float factor = face_solid_angle(f) * LPV_INV_PI * gv_visibility(gv, w);
        vec3 intensity = max(vec3(dot(r, basis), dot(g, basis), dot(b, basis)), vec3(0.0));
        int n = axis_index(face_normal(i, f));
        a.f[n] += factor * intensity;
    }
}

// Sum over axes of flux * sh_cos(axis), per channel: sh_cos(+-e) = (C0, 0, 0, 0) +- C1 e in the
// basis' (1, -y, z, -x) order.
ShRgb expand(AxisFlux a) {
    vec3 total = a.f[0] + a.f[1] + a.f[2] + a.f[3] + a.f[4] + a.f[5];
    vec3 x = a.f[0] - a.f[1], y = a.f[2] - a.f[3], z = a.f[4] - a.f[5];
    ShRgb o;
    o.r = vec4(LPV_SH_COS_C0 * total.r, -LPV_SH_COS_C1 * y.r, LPV_SH_COS_C1 * z.r, -LPV_SH_COS_C1 * x.r);
    o.g = vec4(LPV_SH_COS_C0 * total.g, -LPV_SH_COS_C1 * y.g, LPV_SH_COS_C1 * z.g, -LPV_SH_COS_C1 * x.g);
    o.b = vec4(LPV_SH_COS_C0 * total.b, -LPV_SH_COS_C1 * y.b, LPV_SH_COS_C1 * z.b, -LPV_SH_COS_C1 * x.b);
    return o;
}

AxisFlux no_flux() {
    AxisFlux a;
    for (int n = 0; n < 6; ++n) a.f[n] = vec3(0.0);
    return a;
}

// Scatter: what source `cell` (channels r, g, b) sends into its neighbour cell + d(i); corners
// are the source's own, and the face they share is the source's face on side i.
ShRgb scatter_to(CellCorners k, int i, vec4 r, vec4 g, vec4 b) {
    AxisFlux a = no_flux();
    add_neighbour_flux(a, i, r, g, b, face_gv(k, i));
    return expand(a);
}

#ifdef LPV_GATHER
// What cell `cell` of cascade c receives from its 6 neighbours in one iteration. The face shared
// with the source at cell - d(i) is this cell's face on side i ^ 1 (the one facing the source).
ShRgb gather_cell(int c, ivec3 cell) {
    bool occlusion = (lpv.dims.w & LPV_FLAG_OCCLUSION) != 0u;
    CellCorners k = cell_corners(c, cell, occlusion);
    AxisFlux a = no_flux();
    for (int i = 0; i < LPV_NEIGHBOUR_COUNT; ++i) {
        ivec3 source = cell - neighbour_offset(i);
        if (!lpv_inside(source)) continue;
        ShRgb s = src_load(lpv_texel(c, source));
        add_neighbour_flux(a, i, s.r, s.g, s.b, face_gv(k, i ^ 1));
    }
    return expand(a);
}
#endif

#endif
