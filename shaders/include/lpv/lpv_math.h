// Light Propagation Volumes: the shared maths (SH basis, the 30-face propagation table, the
// per-face propagation factor, GV visibility, injection and resolve helpers).
//
// ONE source of truth for GLSL and C++: this file is written in the common subset of GLSL 4.60 and
// C++/GLM. GLSL includes it directly (#include "lpv/lpv_math.h"); C++ includes it through
// modules/lpv/include/lpv/lpv_math.hpp, which defines LPV_FN as `inline` and wraps it in
// `namespace lpv::shared { using namespace glm; ... }`. Rules for editing it:
//  - no #include, no C++-only or GLSL-only syntax (no references, templates, `out`, array
//    constructors, swizzles beyond .x/.y/.z/.w, built-ins missing from GLM);
//  - every function starts with LPV_FN; globals are `const float NAME = value;` or `const int`;
//  - float literals carry an `f` suffix, so C++ stays in single precision like the GPU;
//  - do not name anything `sample`, `sign`, `input`, `output` (GLSL keywords / built-ins).
//
// Conventions (LPV.md): 2-band real SH, coefficient order (Y00, Y1-1, Y10, Y11). A coefficient
// vector c stored in a cell describes the intensity I(w) = <c, sh_dir(w)> leaving the cell in
// direction w (W/sr per channel). Total flux of a cell = integral of I over the sphere
// = 4 pi * Y00 * c.x = 2 sqrt(pi) * c.x (the linear band integrates to zero).
#ifndef LPV_LPV_MATH_H
#define LPV_LPV_MATH_H

#ifndef LPV_FN
#define LPV_FN
#endif

// ---- constants -----------------------------------------------------------------------------

const float LPV_PI = 3.14159265358979f;
const float LPV_INV_PI = 0.318309886183791f;

// SH basis: Y00 = 1 / (2 sqrt(pi)), |Y1m| = sqrt(3 / (4 pi)).
const float LPV_SH_C0 = 0.282094792f;
const float LPV_SH_C1 = 0.488602512f;
// Clamped cosine lobe projected onto the basis: zonal coefficients sqrt(pi) / 2 and sqrt(pi / 3).
// (Not sqrt(pi) / 3 = 0.5908, a mistake found in public implementations; the tests catch it.)
const float LPV_SH_COS_C0 = 0.886226925f;
const float LPV_SH_COS_C1 = 1.02332671f;
// Integral over the sphere of I(w) per unit DC coefficient: 4 pi * Y00 = 2 sqrt(pi).
const float LPV_DC_TO_FLUX = 3.54490770181103f;

const float LPV_INV_SQRT5 = 0.447213595499958f;

const int LPV_NEIGHBOUR_COUNT = 6;
const int LPV_FACE_COUNT = 5;

// Solid angles (cell size 1, seen from the source cell's centre) of the destination cell's faces:
//  front: the unit square at distance 1.5 facing d: 4 asin(0.1)                  = 0.40066968465
//  side:  a face parallel to d at distance 0.5, spanning 0.5..1.5 along d:
//         2 (atan(0.75 / (0.5 sqrt(2.75))) - pi / 6) = (4 pi - 6 front) / 24    = 0.42343135444
// 6 front + 24 side = 4 pi exactly: the 30 faces tile the sphere once (tested). LPV.md and the
// public implementations quote 0.4234413544 for the side face: a digit slip (3 -> 4 in the fifth
// decimal) that makes the 30 faces sum to 4 pi + 2.4e-4 and breaks exact flux conservation.
const float LPV_FRONT_SOLID_ANGLE = 0.4006696846f;
const float LPV_SIDE_SOLID_ANGLE = 0.4234313544f;

// ---- SH ------------------------------------------------------------------------------------

// The basis evaluated in unit direction w.
LPV_FN vec4 sh_dir(vec3 w) {
    return vec4(LPV_SH_C0, -LPV_SH_C1 * w.y, LPV_SH_C1 * w.z, -LPV_SH_C1 * w.x);
}

// Projection of the clamped cosine lobe max(0, <n, w>) around unit normal n.
LPV_FN vec4 sh_cos(vec3 n) {
    return vec4(LPV_SH_COS_C0, -LPV_SH_COS_C1 * n.y, LPV_SH_COS_C1 * n.z, -LPV_SH_COS_C1 * n.x);
}

// ---- propagation geometry ------------------------------------------------------------------
// Neighbour i (0..5 = +X, -X, +Y, -Y, +Z, -Z) pairs a source and a destination cell;
// neighbour_dir(i) = d points from the source to the destination. Gather: the destination cell c
// reads its source at c - d. Scatter: the source cell c writes its destination at c + d.
// Faces f of the destination cell lit by that source: 0 = front (normal d), 1..4 = sides with
// tangents +u, -u, +v, -v of the orthonormal basis (d, u, v), u = the axis after d's axis,
// v = cross(d, u). A real basis, not a component-wise product: multiplying d component-wise by
// fixed tangents zeroes the side directions for +-Z and half of them for +-X/+-Y.

LPV_FN vec3 neighbour_dir(int i) {
    vec3 d = vec3(0.0f);
    d[i / 2] = (i % 2 == 0) ? 1.0f : -1.0f;
    return d;
}

LPV_FN ivec3 neighbour_offset(int i) {
    ivec3 o = ivec3(0);
    o[i / 2] = (i % 2 == 0) ? 1 : -1;
    return o;
}

LPV_FN vec3 neighbour_u(int i) {
    vec3 u = vec3(0.0f);
    u[(i / 2 + 1) % 3] = 1.0f;
    return u;
}

LPV_FN vec3 neighbour_v(int i) {
    return cross(neighbour_dir(i), neighbour_u(i));
}

// Tangent of side face f (1..4): +u, -u, +v, -v.
LPV_FN vec3 side_tangent(int i, int f) {
    vec3 t = (f <= 2) ? neighbour_u(i) : neighbour_v(i);
    return (f % 2 == 1) ? t : -t;
}

// Unit direction from the source centre to the centre of face f: d for the front (centre 1.5 d),
// (2 d + t) / sqrt(5) for a side (centre d + 0.5 t).
LPV_FN vec3 face_dir(int i, int f) {
    vec3 d = neighbour_dir(i);
    return (f == 0) ? d : (2.0f * d + side_tangent(i, f)) * LPV_INV_SQRT5;
}

// Normal of the VPL that the light crossing face f is reprojected into (the face's outward
// normal as seen from the source): d for the front, t for a side.
LPV_FN vec3 face_normal(int i, int f) {
    return (f == 0) ? neighbour_dir(i) : side_tangent(i, f);
}

LPV_FN float face_solid_angle(int f) {
    return (f == 0) ? LPV_FRONT_SOLID_ANGLE : LPV_SIDE_SOLID_ANGLE;
}

// ---- propagation ---------------------------------------------------------------------------

// Fraction of light travelling in direction w that passes the geometry volume's blocking
// potential gv (SH of the blockers' A / s^2 * max(0, <n, -w>), sampled at the shared face).
LPV_FN float gv_visibility(vec4 gv, vec3 w) {
    return 1.0f - clamp(dot(gv, sh_dir(-w)), 0.0f, 1.0f);
}

// Unoccluded flux factor through face f: the flux W_f * I(w_f) leaving the source through the
// face, divided by pi because it becomes a new VPL (coefficients F / pi * sh_cos(normal), the
// injection rule, whose lobe integrates to F). The paper's W_f / (4 pi) would make each step keep
// only a quarter of the flux (NVIDIA's sample multiplies it back with an "amplifier" of ~4);
// W_f / pi conserves flux wherever I >= 0 on the whole sphere, because the 30 faces tile it.
// The clamp drops the negative lobe of the 2-band intensity (light cannot flow backwards).
LPV_FN float face_flux(vec4 c, int i, int f) {
    return face_solid_angle(f) * LPV_INV_PI * max(0.0f, dot(c, sh_dir(face_dir(i, f))));
}

// One channel's contribution of a source cell with coefficients c through neighbour i's 5 faces.
LPV_FN vec4 propagate_channel(vec4 c, vec4 gv, int i) {
    vec4 sum = vec4(0.0f);
    for (int f = 0; f < LPV_FACE_COUNT; ++f) {
        float flux = face_flux(c, i, f) * gv_visibility(gv, face_dir(i, f));
        sum += flux * sh_cos(face_normal(i, f));
    }
    return sum;
}

// The three channels of one cell.
struct ShRgb {
    vec4 r;
    vec4 g;
    vec4 b;
};

// What a destination cell receives from one source (its neighbour i, at dst - neighbour_dir(i)),
// given the source's channels and the GV sampled at the face they share (vec4(0) = no occlusion).
// The same call serves gather (sum over i at the destination) and scatter (add into src + d).
LPV_FN ShRgb propagate_neighbour(int i, vec4 src_r, vec4 src_g, vec4 src_b, vec4 gv) {
    ShRgb o;
    o.r = propagate_channel(src_r, gv, i);
    o.g = propagate_channel(src_g, gv, i);
    o.b = propagate_channel(src_b, gv, i);
    return o;
}

// Normalised texture coordinate at which to sample the GV (a 3D texture of n^3 texels, GV texel
// centre k at LPV cell corner k, linear filtering, transparent-black border) for the face between
// destination cell dst and its source dst - neighbour_dir(i): the face centre, in GV texel units
// dst + 0.5 - 0.5 d, lies between 4 texel centres, so the hardware returns their average.
LPV_FN vec3 gv_face_texcoord(ivec3 dst, int i, int n) {
    return (vec3(dst) + 1.0f - 0.5f * neighbour_dir(i)) / float(n);
}

// ---- injection and resolve -----------------------------------------------------------------

// Coefficients of a VPL of flux F (one channel) and unit normal n: I(w) = F / pi * max(0, <n, w>).
LPV_FN vec4 vpl_coeffs(vec3 n, float flux) {
    return sh_cos(n) * (flux * LPV_INV_PI);
}

// Blocking potential of a surfel of area A and unit normal n in a GV cell of size s.
LPV_FN vec4 blocking_coeffs(vec3 n, float area, float cell_size) {
    return sh_cos(n) * clamp(area / (cell_size * cell_size), 0.0f, 1.0f);
}

// Irradiance-like response at a surface of unit normal n to the intensity c arriving there: the
// light that reaches it travels against n, so evaluate the clamped cosine lobe of -n.
LPV_FN float irradiance(vec4 c, vec3 n) {
    return max(0.0f, dot(c, sh_cos(-n)));
}

// Total flux (one channel) of a cell: the integral of I(w) over the sphere.
LPV_FN float cell_flux(vec4 c) {
    return LPV_DC_TO_FLUX * c.x;
}

#endif
