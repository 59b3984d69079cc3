// Light Propagation Volumes: the shared maths (SH basis, the 30-face propagation table, the
// per-face propagation factor, the geometry volume's face coverage, the emitter mask, injection
// and resolve helpers).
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
// direction w per unit of the cell's cross-section s^2 (W/(sr m^2) per channel: the injection
// divides a VPL's flux by s^2). Stored that way, a value is irradiance-like whatever the cell
// size: cascades of any size, and scenes of any scale and sun, share the range of an f16 volume
// (a 1000 W/m^2 sun on 10 m cells stored per cell would overflow it), and the resolve needs no
// division. "Flux" below is per s^2 as well. Total flux of a cell = integral of I over the
// sphere = 4 pi * Y00 * c.x = 2 sqrt(pi) * c.x (the linear band integrates to zero).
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
// The pencils of those faces: (1 / W_f) * the integral of w over the face's solid angle, the mean
// direction vector of the light that crosses it (shorter than 1 because the face spans 21-27
// degrees; tests/lpv/face_table_test.cpp integrates them): the front face's along d, a side
// face's in the plane of d and its tangent t, 33 degrees from d (the face centre's direction is
// 26.6 degrees from d: the side face is seen obliquely, its far half subtends less).
const float LPV_FRONT_PENCIL = 0.9669153f;
const float LPV_SIDE_PENCIL_D = 0.7990823f;
const float LPV_SIDE_PENCIL_T = 0.5180842f;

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

// The pencil of face f (see LPV_FRONT_PENCIL).
LPV_FN vec3 face_pencil(int i, int f) {
    vec3 d = neighbour_dir(i);
    return (f == 0) ? LPV_FRONT_PENCIL * d
                    : LPV_SIDE_PENCIL_D * d + LPV_SIDE_PENCIL_T * side_tangent(i, f);
}

// ---- propagation ---------------------------------------------------------------------------

// ---- geometry volume: face coverage ---------------------------------------------------------
// The GV stores, for every face between two LPV cells, how much of it the scene's surfaces
// cover: the projected area, onto the face, of the surfels (RSM texels, G-buffer pixels) that lie
// between the two cells' centres, divided by s^2. Light from one cell to its neighbour crosses
// their shared face (all 30 rays from a source centre to a destination's faces pass through it),
// so a step passes 1 - min(1, coverage) of it. Texel (i, j, k) holds the coverage of cell
// (i, j, k)'s three lower faces (.x: the face at x = i, between cells i - 1 and i; .y, .z alike);
// a surfel at cell coordinate u belongs, for axis a, to the face round(u_a) along a and to cell
// floor(u_b) across it (face_texel).
//
// Why not the paper's SH blocking potential (sh_cos(n) A / s^2, evaluated against the light's
// direction): a 2-band lobe reaches 3/4, not 1, so a solid wall passed a quarter of the head-on
// light at every step; it blocked only light arriving at its front, so a wall seen from its lit
// side by the sun and from its dark side by the camera could block neither way; and it dimmed
// light running along a floor by a quarter per step. Measured on the truth kit's divided room
// (tests/truth/README.md): the dark half got 7x its truth through the sunlit roof.

// The coverage a surfel of area A and unit normal n adds to the faces of its three axes.
LPV_FN vec3 surfel_coverage(vec3 n, float area, float cell_size) {
    return abs(n) * (area / (cell_size * cell_size));
}

// The GV texel whose `axis` face a surfel at continuous cell coordinate u (cell k spans [k, k+1))
// covers.
LPV_FN ivec3 face_texel(vec3 u, int axis) {
    ivec3 t = ivec3(floor(u));
    t[axis] = int(floor(u[axis] + 0.5f));
    return t;
}

// Where a surfel at continuous cell coordinate u lies along `axis` from the face it covers
// (face_texel), in cells: -0.5 to 0.5. The GV keeps the coverage-weighted mean per face (the
// resolve's occlusion-aware interpolation, resolve_block_coordinate).
LPV_FN float face_offset(vec3 u, int axis) {
    return u[axis] - floor(u[axis] + 0.5f);
}

// Fraction of light that passes a face of the given coverage.
LPV_FN float gv_visibility(float coverage) {
    return 1.0f - clamp(coverage, 0.0f, 1.0f);
}

// How a step evaluates and reprojects the light that crosses a face of the destination
// (Settings::propagation):
//  - standard (the paper's): the source's intensity at the face centre's direction w_f times
//    the face's solid angle, reprojected into a VPL on the face's normal (the front face: d; a
//    side face: its tangent t, 90 degrees from d), so that 4/5 of a beam's light turns sideways
//    every step;
//  - pencil (the default): the source's intensity integrated over the face (exact for a 2-band
//    function: <c, sh_dir(pencil)> W_f), kept as that pencil of light, the SH projection of what
//    crosses the face (pi F (C0, C1 pencil)), instead of a cosine lobe around a normal: a beam
//    keeps going where it went. Measured in the open (tests/lpv/propagation_test.cpp): after 16
//    steps a beam's light is on average 8.1 cells from its source instead of 4.3 (a ballistic
//    beam: 16), so light reaches receivers several cells away instead of diffusing around its
//    emitter;
//  - direction-preserving: the pencil step for the diffuse part of a cell's light, and its
//    collimated part kept in its exact direction (beam_split, below).
const int LPV_PROPAGATION_STANDARD = 0;
const int LPV_PROPAGATION_PENCIL = 1;
const int LPV_PROPAGATION_DIRECTION_PRESERVING = 2;

// The direction (or pencil vector) at which the source's intensity is evaluated for face f.
LPV_FN vec3 face_sample_dir(int i, int f, int mode) {
    return mode != LPV_PROPAGATION_STANDARD ? face_pencil(i, f) : face_dir(i, f);
}

// The vector whose lobe the light crossing face f becomes in the destination, and the band-1
// factor of that lobe per unit flux: a cosine lobe sh_cos(n) (C1 = sqrt(pi/3)) for standard
// reprojection, the pencil pi sh_dir(p) (C1 = pi |Y1|) for the pencil and direction-preserving
// steps; their constant terms are the same, sqrt(pi) / 2, so both carry the flux F they are given.
LPV_FN vec3 reprojection_vector(int i, int f, int mode) {
    return mode != LPV_PROPAGATION_STANDARD ? face_pencil(i, f) : face_normal(i, f);
}

// The same vectors as weights of d and of the face's tangent t (side_tangent; 0 for the front):
// face_sample_dir(i, f, mode) = w.x d + w.y t for w = face_sample_weights(f, mode), and
// reprojection_vector likewise with reprojection_weights. They do not depend on the neighbour,
// which is what lets the GPU's step share terms between the 5 faces (lpv/propagate.glsl,
// add_neighbour); tests/lpv/face_table_test.cpp checks them against the vectors.
LPV_FN vec2 face_sample_weights(int f, int mode) {
    if (mode != LPV_PROPAGATION_STANDARD) {
        return f == 0 ? vec2(LPV_FRONT_PENCIL, 0.0f) : vec2(LPV_SIDE_PENCIL_D, LPV_SIDE_PENCIL_T);
    }
    return f == 0 ? vec2(1.0f, 0.0f) : vec2(2.0f * LPV_INV_SQRT5, LPV_INV_SQRT5);
}

LPV_FN vec2 reprojection_weights(int f, int mode) {
    if (mode != LPV_PROPAGATION_STANDARD) return face_sample_weights(f, mode);
    return f == 0 ? vec2(1.0f, 0.0f) : vec2(0.0f, 1.0f);
}

LPV_FN float reprojection_band1(int mode) {
    return mode != LPV_PROPAGATION_STANDARD ? LPV_PI * LPV_SH_C1 : LPV_SH_COS_C1;
}

// The lobe, per unit flux, that the light crossing face f becomes.
LPV_FN vec4 reprojected_lobe(int i, int f, int mode) {
    vec3 r = reprojection_vector(i, f, mode);
    float k = reprojection_band1(mode);
    return vec4(LPV_SH_COS_C0, -k * r.y, k * r.z, -k * r.x);
}

// The clamp max(0, I) keeps a 2-band lobe's negative part from flowing backwards, but it adds
// that part to the flux: for I(w) = m (1 + g cos t) (m the mean intensity, g = |band 1| / band 0
// as an intensity ratio) the clamped integral over the sphere is 4 pi m for g <= 1 and
// pi m (2 + g + 1/g) for g > 1 (9/8 of the flux for a VPL's cosine lobe, g = 2). Every face flux
// of a source is multiplied by the inverse, so that a step conserves flux (within the 30-face
// quadrature's error, tests/lpv/propagation_test.cpp) instead of growing it by up to 14 % per
// step, which made the accumulated light depend on the number of iterations even more.
// The pencil step (and the direction-preserving one's rest) clamps the intensity averaged over
// a face, whose band 1 is shortened by the pencil's length (0.95-0.97): its g is that much
// smaller.
const float LPV_PENCIL_LENGTH = 0.955f;

LPV_FN float clamp_compensation(vec4 c, int mode) {
    float m = LPV_SH_C0 * c.x;
    if (!(m > 0.0f)) return 1.0f;
    float g = LPV_SH_C1 * length(vec3(c.y, c.z, c.w)) / m;
    if (mode != LPV_PROPAGATION_STANDARD) g *= LPV_PENCIL_LENGTH;
    return g > 1.0f ? 4.0f / (2.0f + g + 1.0f / g) : 1.0f;
}

// Unoccluded flux factor through face f: the flux W_f * I(w_f) leaving the source through the
// face, divided by pi because it becomes a new VPL (coefficients F / pi * sh_cos(normal), the
// injection rule, whose lobe integrates to F). The paper's W_f / (4 pi) would make each step keep
// only a quarter of the flux (NVIDIA's sample multiplies it back with an "amplifier" of ~4);
// W_f / pi conserves flux wherever I >= 0 on the whole sphere, because the 30 faces tile it.
// The clamp drops the negative lobe of the 2-band intensity (light cannot flow backwards), and
// `compensation` (clamp_compensation of c) takes back the flux the clamp adds.
LPV_FN float face_flux(vec4 c, int i, int f, float compensation, int mode) {
    return face_solid_angle(f) * LPV_INV_PI *
           max(0.0f, dot(c, sh_dir(face_sample_dir(i, f, mode)))) * compensation;
}

// The direction-preserving step (the paper's first extension, Settings::propagation =
// DirectionPreserving). The paper proposes carrying the injected cosine lobe beside the SH as a
// mask; we carry nothing more, and instead stop the 2-band lobe from being rebuilt around the
// faces' axes. The pencil step rebuilds one in every cell, so a beam spreads like a cosine lobe
// at each step and turns towards the axes of the faces it crosses: a beam 36 degrees above the
// floor through a doorway landed 7 cells short of where the geometry puts it
// (tests/lpv/propagation_test.cpp). This step splits each source's light first. Its mean
// cosine g (|first moment| / flux: 1 for a single direction, 2/3 for a VPL's cosine lobe, 1/2
// for uniform radiance over a hemisphere) above LPV_BEAM_THRESHOLD = t says how much of it is
// collimated: a fraction (g - t) / (1 - t) of the flux, along the mean direction D, leaves as a
// bundle of parallel rays. Into neighbour i the bundle sends the share max(0, <D, d_i>) / |D|_1
// (what crosses face i of a bundle filling the cell, per unit of Manhattan distance: its
// centroid moves along D) and keeps its direction exactly (the destination receives a pencil
// of length 1). The rest, whose mean cosine is then t, takes the pencil step. Light from a point
// leaves as bundles that fan out radially, as rays from a point do; light arriving from many
// directions stays diffuse. The threshold: light more collimated than a hemisphere of uniform
// radiance; the doorway beam lands 0.1 cells from the geometry with it (2/3: 4 cells short).
// The cost of the bundles: light from an emitter a cell wide leaves it too collimated, so that a
// sunlit floor patch lights the ceiling above it as a spot (the truth kit's Cornell box,
// tests/truth/README.md), which is why it is not the default.
const float LPV_BEAM_THRESHOLD = 0.5f;

// A source channel split into its collimated bundle and the diffuse rest.
struct BeamSplit {
    vec4 diffuse;  // the rest's coefficients
    vec3 dir;      // the bundle's direction (unit, or 0)
    float flux;    // the bundle's flux (per s^2, like cell_flux)
};

LPV_FN BeamSplit beam_split(vec4 c) {
    BeamSplit s;
    s.diffuse = c;
    s.dir = vec3(0.0f);
    s.flux = 0.0f;
    vec3 moment = vec3(-c.w, -c.y, c.z);  // the basis' band 1 in (x, y, z) order
    float length_b = length(moment);
    if (!(c.x > 0.0f) || !(length_b > 0.0f)) return s;
    float g = LPV_SH_C1 * length_b / (3.0f * LPV_SH_C0 * c.x);
    float alpha = clamp((g - LPV_BEAM_THRESHOLD) / (1.0f - LPV_BEAM_THRESHOLD), 0.0f, 1.0f);
    s.dir = moment / length_b;
    s.flux = alpha * LPV_DC_TO_FLUX * c.x;
    // A single direction's coefficients are flux * sh_dir(D); what is left has mean cosine t.
    s.diffuse = alpha >= 1.0f ? vec4(0.0f) : c - s.flux * sh_dir(s.dir);
    return s;
}

// The share of a bundle along unit D that enters neighbour i.
LPV_FN float beam_share(vec3 dir, int i) {
    float l1 = abs(dir.x) + abs(dir.y) + abs(dir.z);
    return l1 > 0.0f ? max(0.0f, dot(dir, neighbour_dir(i))) / l1 : 0.0f;
}

// The flux (face_flux's units, 1/pi of the physical) a split source sends into neighbour i as a
// bundle; it arrives as a lobe of vector s.dir (reprojected_lobe's form, band 1 factor pi C1).
LPV_FN float beam_flux(BeamSplit s, int i, float visibility) {
    return s.flux * beam_share(s.dir, i) * visibility * LPV_INV_PI;
}

// One channel's contribution of a source cell with coefficients c through neighbour i's 5 faces,
// `visibility` the fraction that passes the face they share (gv_visibility).
LPV_FN vec4 propagate_channel(vec4 c, float visibility, int i, int mode) {
    vec4 sum = vec4(0.0f);
    if (mode == LPV_PROPAGATION_DIRECTION_PRESERVING) {
        BeamSplit s = beam_split(c);
        float k = reprojection_band1(mode);
        sum += beam_flux(s, i, visibility) *
               vec4(LPV_SH_COS_C0, -k * s.dir.y, k * s.dir.z, -k * s.dir.x);
        c = s.diffuse;
    }
    float compensation = clamp_compensation(c, mode) * visibility;
    for (int f = 0; f < LPV_FACE_COUNT; ++f) {
        sum += face_flux(c, i, f, compensation, mode) * reprojected_lobe(i, f, mode);
    }
    return sum;
}

// ---- emitter mask ----------------------------------------------------------------------------
// Beside its SH, every cell carries a mask m = (M, W): W the luminance flux of its light and M
// the sum of that flux times the normal of the surface that emitted it (a VPL of normal n adds
// (F n, F); propagation hands a source's mean emitter normal on with the flux it sends). Light
// from a surface of normal n0 travels only into n0's hemisphere, and a surface of normal n
// receives only light travelling against n: so a surface cannot receive light from emitters
// facing its own way, and a sunlit floor does not light itself. The 2-band SH alone cannot tell
// that light from light arriving at the floor (its lateral lobes' constant term reaches every
// direction): measured against Cycles, a sunlit floor got 2-6x its one-bounce light, nearly all
// of it its own. kappa = |M| / W (1: every emitter faced the same way) says how far the mask
// applies.

// The light of one cell: three SH channels and the emitter mask.
struct LpvCell {
    vec4 r;
    vec4 g;
    vec4 b;
    vec4 m;
};

LPV_FN float luminance_of(vec3 rgb) {
    return 0.2126f * rgb.x + 0.7152f * rgb.y + 0.0722f * rgb.z;
}

// The floors' volumes (lpv::Settings::floor_volumes): every emitter's light but that of those
// facing up, a normal's y over half its length (a merged VPL's mean normal is shorter than 1),
// which a floor cannot receive and whose mask, where they share cells with a wall's, took the
// wall's light from the floor too. A receiver reads them instead of the whole light where it is a
// floor: its unit normal within 45 degrees of up (is_floor; between 45 and 60 degrees a surface
// can still receive some of the light of emitters facing up). The choice is a step, not a
// blend: the resolve reads one set or the other per pixel, at the cost of one.
LPV_FN bool faces_up(vec3 n) {
    return n.y > 0.5f * length(n);
}
LPV_FN bool is_floor(vec3 n) {
    return n.y > 0.70710678f;
}

// The mask of a VPL of luminance flux `flux` and unit normal n.
LPV_FN vec4 vpl_mask(vec3 n, float flux) {
    return vec4(n * flux, flux);
}

// What a source cell with mask m gives a neighbour to which it sends luminance flux `sent`: the
// same mean emitter normal, weighted by the flux that travels.
LPV_FN vec4 mask_carry(vec4 m, float sent) {
    return m.w > 0.0f ? m * (sent / m.w) : vec4(0.0f);
}

// Total flux (one channel) of a cell: the integral of I(w) over the sphere.
LPV_FN float cell_flux(vec4 c) {
    return LPV_DC_TO_FLUX * c.x;
}

// What a destination cell receives from one source (its neighbour i, at dst - neighbour_dir(i)),
// given the source's light and the visibility through the face they share (1 = no occlusion).
// The same call serves gather (sum over i at the destination) and scatter (add into src + d).
LPV_FN LpvCell propagate_neighbour(int i, LpvCell src, float visibility, int mode) {
    LpvCell o;
    o.r = propagate_channel(src.r, visibility, i, mode);
    o.g = propagate_channel(src.g, visibility, i, mode);
    o.b = propagate_channel(src.b, visibility, i, mode);
    o.m = mask_carry(src.m, luminance_of(vec3(cell_flux(o.r), cell_flux(o.g), cell_flux(o.b))));
    return o;
}

// ---- injection -------------------------------------------------------------------------------

// The most VPLs a block of rendered RSM texels may become, one per cell its texels go into
// (Settings::rsm_supersample, shaders/lpv/rsm_vpls.comp; lpv::rsm_vpl_slots gives a block of
// k x k texels 2k, at most this many; the last one takes the texels of the cells beyond).
const int LPV_VPL_MAX_SLOTS = 16;

// Where a VPL at p of normal n goes: the cell containing this point (half a cell along n).
LPV_FN vec3 vpl_target(vec3 p, vec3 n, float s) {
    return p + 0.5f * s * n;
}

// The cell of a grid of n cells per axis (min corner `origin`, cell size s) that holds point q,
// each coordinate clamped to [-1, n] (every cell outside is one of those, which the injection
// drops), packed so that keys increase with z, then y, then x: the order in which lpv.rsm.vpls
// gives a block's cells their VPLs.
LPV_FN int vpl_cell_key(vec3 q, vec3 origin, float s, int n) {
    ivec3 c = clamp(ivec3(floor((q - origin) / s)), ivec3(-1), ivec3(n));
    int w = n + 2;
    return (c.x + 1) + w * ((c.y + 1) + w * (c.z + 1));
}

// The min corner of the cell of key `key` (vpl_cell_key).
LPV_FN vec3 vpl_key_corner(int key, vec3 origin, float s, int n) {
    int w = n + 2;
    ivec3 c = ivec3(key % w, (key / w) % w, key / (w * w)) - ivec3(1);
    return origin + vec3(c) * s;
}

// The position of the VPL merged from texels whose luminance-weighted mean target is q and mean
// normal n, all bound for the cell of min corner `lo` (size s): q kept inside that cell by a
// hundredth of it (so that rounding on the way to the injection cannot move it out), less
// s/2 n, so that vpl_target of it with normal n is that point of the cell.
LPV_FN vec3 merged_vpl_position(vec3 q, vec3 n, vec3 lo, float s) {
    return clamp(q, lo + 0.01f * s, lo + 0.99f * s) - 0.5f * s * n;
}

// A face the sun grazes is a sliver in the RSM, thinner than a rendered texel, and each texel
// whose centre falls on it carries a whole texel's flux (the light crossing the texel's area,
// most of which passes the sliver and lands behind it): right on average, but a coin toss per
// texel, and one that the emitter mask amplifies where such a face stands in a sunlit floor's
// cells (a side's light unmasks the floor's own: the Cornell box's indirect mean once jumped by
// 20 % in one 0.5 degree step of the sun, where Cycles' moved 0.2 %; tests/truth/README.md).
// So lpv.rsm.vpls weighs a texel by min(1, <n, l> / LPV_RSM_GRAZING), l towards the sun (84.3
// degrees of incidence and beyond fade), and rescales its block so that the block keeps its
// flux, per channel: a grazing texel's light goes to the block's other texels, as the light
// passing a sliver falls on what lies behind it, and a block of grazing texels alone keeps its
// own. The floor keeps every weight positive, so that the rescale stays finite.
const float LPV_RSM_GRAZING = 0.1f;
LPV_FN float rsm_grazing_weight(vec3 n, vec3 to_sun) {
    return clamp(dot(n, to_sun) / LPV_RSM_GRAZING, 1.0f / 256.0f, 1.0f);
}

// The factor per channel that returns a block's weighted flux `weighted` to its sum `total`.
LPV_FN vec3 rsm_grazing_rescale(vec3 total, vec3 weighted) {
    return vec3(weighted.x > 0.0f ? total.x / weighted.x : 1.0f,
                weighted.y > 0.0f ? total.y / weighted.y : 1.0f,
                weighted.z > 0.0f ? total.z / weighted.z : 1.0f);
}

// Coefficients of a VPL of flux F (one channel) and unit normal n: I(w) = F / pi * max(0, <n, w>).
LPV_FN vec4 vpl_coeffs(vec3 n, float flux) {
    return sh_cos(n) * (flux * LPV_INV_PI);
}

// ---- more bounces (Settings::bounces) -------------------------------------------------------
// A cell's own face in axis direction d, seen from its centre: solid angle 4 pi / 6 and
// projected solid angle (the integral of <w, d> over it) pi x 0.554124 (the form factor from a
// point to the square a half side away, four quadrants of X = Y = 1).
const float LPV_CELL_FACE_SOLID_ANGLE = 2.09439510f;
const float LPV_CELL_FACE_PROJECTED = 1.74083967f;

// The kernel whose product with a cell's coefficients is the flux (per unit of cross-section,
// like the injection's) of its light that leaves through its own face in direction d: the
// integral of I(w) over the face's solid angle. The six faces' kernels sum to the cell's total
// flux (the linear band cancels), so a propagation step moves that much through each face.
LPV_FN vec4 cell_face_kernel(vec3 d) {
    float p = LPV_SH_C1 * LPV_CELL_FACE_PROJECTED;
    return vec4(LPV_SH_C0 * LPV_CELL_FACE_SOLID_ANGLE, -p * d.y, p * d.z, -p * d.x);
}

// ---- resolve ---------------------------------------------------------------------------------
// A surface point p with normal n reads the accumulated light at q = p + LPV_RESOLVE_OFFSET s n,
// half a cell in front of it, where the light arriving at it has not yet been absorbed by the
// cells' blockers, with trilinear weights from which the cells behind the surface's plane are
// taken out: they hold light from the other side of a thin wall or a floor. The weights are
// separable so that one hardware-filtered fetch per volume realises them: along each axis a the
// two cells around q get their linear weights times resolve_plane_weight of their distance in
// front of p along that axis, n_a (c_a - p_a) / s, renormalised; that is exact for the axis-aligned
// normals of architecture and a close product form for the others.
const float LPV_RESOLVE_OFFSET = 0.5f;

// Weight factor of a cell whose centre lies `d` cells in front of the surface (signed): 0 behind
// a quarter of a cell, 1 in front of a quarter, linear between.
LPV_FN float resolve_plane_weight(float d) {
    return clamp(2.0f * d + 0.5f, 0.0f, 1.0f);
}

// The 2x2x2 block of cells whose trilinear weights the resolve of surface point p (unit normal n)
// uses, in a grid of `cells` cells per axis, cell size s and min corner `origin`: `lower` the
// block's lower cell (cell indices as floats), t the plain trilinear fractions of
// q = p + LPV_RESOLVE_OFFSET s n (0 at the lower cells' centres), and w0, w1 the lower and upper
// cells' weights per axis (linear, times resolve_plane_weight).
struct ResolveBlock {
    vec3 lower;
    vec3 t;
    vec3 w0;
    vec3 w1;
};

LPV_FN ResolveBlock resolve_block(vec3 p, vec3 n, vec3 origin, float s, int cells) {
    vec3 q = p + LPV_RESOLVE_OFFSET * s * n;
    vec3 u = clamp((q - origin) / s - 0.5f, vec3(0.0f), vec3(float(cells - 1)));
    ResolveBlock b;
    b.lower = min(floor(u), vec3(float(cells - 2)));
    vec3 t = u - b.lower;
    b.t = t;
    vec3 c0 = origin + (b.lower + 0.5f) * s;  // the lower cells' centres
    vec3 d0 = n * (c0 - p) / s;
    vec3 d1 = d0 + n;
    b.w0 = (1.0f - t) * vec3(resolve_plane_weight(d0.x), resolve_plane_weight(d0.y),
                             resolve_plane_weight(d0.z));
    b.w1 = t * vec3(resolve_plane_weight(d1.x), resolve_plane_weight(d1.y),
                    resolve_plane_weight(d1.z));
    return b;
}

// The cell whose geometry-volume texel holds the faces between the block's two cells along each
// axis, one per component: its upper cell (lower + 1), whose three lower faces those are in the
// block's upper rows. One texel, not the row of q's own cell per axis (three texels): on the
// truth kit the same scores to 0.01, and 0.94x of the resolve's time on lavapipe.
LPV_FN vec3 resolve_face_cell(ResolveBlock b) {
    return b.lower + 1.0f;
}

// Occlusion-aware interpolation: the resolve's point cannot see through a blocker. Along each
// axis the face between the block's two cells (resolve_face_cell) has a coverage and the mean position of what covers it (face_offset, in cells from the face);
// the cell on the far side of that position from q loses that share of its weight. A sunlit
// roof's light then does not reach a wall just under the ceiling across a cell that straddles
// the slab, nor a thin divider's light the far side of it (the plane weights above only take out
// what lies behind the receiver's own plane), while a point in front of a wall that lies inside
// a cell, beyond the face that it covers, still reads the cell in front. Measured on the truth
// kit (tests/truth/README.md): at five of ten cell sizes of 0.8-1.25x its default the divided
// room's correlation fell to 0.18-0.73 (the tops of its dark walls lit by the sunlit roof), and
// its energy rose to 2.6x; with it, 0.88-0.92 at all ten.
// Separable, like the plane weights, so one hardware-filtered fetch per volume realises it.
// Returns the continuous cell coordinate (cell k's centre at k + 0.5, as a texture's texel
// centres) at which to sample.
LPV_FN vec3 resolve_block_coordinate(ResolveBlock b, vec3 coverage, vec3 offset) {
    vec3 cov = clamp(coverage, vec3(0.0f), vec3(1.0f));
    vec3 at = b.t - 0.5f;  // q, in cells from the face
    vec3 w0 = b.w0 * (vec3(1.0f) - cov * (vec3(1.0f) - step(at, offset)));  // offset < at
    vec3 w1 = b.w1 * (vec3(1.0f) - cov * (vec3(1.0f) - step(offset, at)));  // offset > at
    vec3 sum = w0 + w1;
    vec3 t = b.t;  // where both weights are 0 (q outside the grid)
    if (sum.x > 0.0f) t.x = w1.x / sum.x;
    if (sum.y > 0.0f) t.y = w1.y / sum.y;
    if (sum.z > 0.0f) t.z = w1.z / sum.z;
    return b.lower + 0.5f + t;
}

// The same coordinate with every face open (no geometry volume; math_check.comp's test of it).
LPV_FN vec3 resolve_cell_coordinate(vec3 p, vec3 n, vec3 origin, float s, int cells) {
    return resolve_block_coordinate(resolve_block(p, n, origin, s, cells), vec3(0.0f), vec3(0.0f));
}

// Irradiance-like response at a surface of unit normal n to the intensity c arriving there: the
// light that reaches it travels against n, so evaluate the clamped cosine lobe of -n.
LPV_FN float irradiance(vec4 c, vec3 n) {
    return max(0.0f, dot(c, sh_cos(-n)));
}

// The resolve kernel with the emitter mask m: the SH projection k of
//     K(w) = max(0, <u, w>) H(<m0, w>),   u = -n (light travelling against n),
// H the indicator of the emitters' hemisphere (m0 = M / |M|), blended with the plain cosine lobe
// (kernel and irradiance <c, k> as masked_kernel and masked_irradiance):
//     k = (1 - kappa^4) sh_cos(u) + kappa^4 K.
// Closed form of K's projection, with cos(beta) = <u, m0> (derivation in tests/lpv/mask_test.cpp):
//     integral of K = pi/2 (1 + cos beta),   integral of K w = 2/3 ((pi - beta) u + sin(beta) m0),
// the clamped cosine (pi, 2 pi/3 u) for m0 = u and zero for m0 = -u. kappa is raised to the
// fourth power because a cell whose light comes mostly, not only, from emitters facing the
// receiver's way also holds light from others that does reach it (a wall's light beside a
// sunlit floor): measured on the truth kit (tests/truth/README.md), kappa^1, ^2, ^4, ^8 gave the
// courtyard 0.53, 0.66, 0.83, 1.02 of its indirect energy at the same correlation (0.94-0.95)
// and the town 1.06, 1.19, 1.33, 1.44 (at its cell size then): the fourth power stays within the
// kit's range everywhere.
LPV_FN vec4 masked_kernel(vec3 n, vec4 m) {
    float len = length(vec3(m.x, m.y, m.z));
    float kappa = m.w > 0.0f ? clamp(len / m.w, 0.0f, 1.0f) : 0.0f;
    float k4 = kappa * kappa * kappa * kappa;
    vec3 u = -n;
    vec3 m0 = len > 0.0f ? vec3(m.x, m.y, m.z) / len : u;
    float cb = clamp(dot(u, m0), -1.0f, 1.0f);
    float beta = acos(cb);
    float a = LPV_PI * (1.0f - 0.5f * k4 * (1.0f - cb));
    vec3 b = 0.666666667f * ((LPV_PI - k4 * beta) * u + (k4 * sqrt(1.0f - cb * cb)) * m0);
    // In the basis order (Y00, Y1-1, Y10, Y11) = (C0, -C1 y, C1 z, -C1 x).
    return vec4(LPV_SH_C0 * a, -LPV_SH_C1 * b.y, LPV_SH_C1 * b.z, -LPV_SH_C1 * b.x);
}

LPV_FN float masked_irradiance(vec4 c, vec3 n, vec4 m) {
    return max(0.0f, dot(c, masked_kernel(n, m)));
}

// The irradiance (per channel, in the volume's units) of a resolved cell value at normal n, with
// or without the emitter mask.
LPV_FN vec3 cell_irradiance(LpvCell c, vec3 n, bool mask) {
    vec4 k = mask ? masked_kernel(n, c.m) : sh_cos(-n);
    return max(vec3(0.0f), vec3(dot(c.r, k), dot(c.g, k), dot(c.b, k)));
}

#endif
