// Per-cell propagation logic of every propagation shader (compute gather and scatter, graphics
// gather fragment and scatter geometry shader), written once. Include after lpv/frame.glsl and
// lpv/lpv_math.h, having defined
//   vec4 gv_load(ivec3 texel)       a GV texel (an imageLoad: llvmpipe's cheapest read)
// and, for gather_cell (compiled when LPV_GATHER is defined),
//   LpvCell src_load(ivec3 texel)   the previous iteration's light at a texel.
//
// The maths is lpv_math.h's (propagate_neighbour, the CPU reference's), arranged for the GPU:
//  - a face between a cell and a neighbour is one of that cell's 6 faces: 4 GV fetches per cell
//    (its own texel and 3 neighbours') give all of them;
//  - a reprojected lobe is linear in its vector, so the lobes a destination receives (30 of them,
//    on axis normals or along the faces' pencils) are summed as their flux and their
//    flux-weighted vectors (12 scalars) and expanded into coefficients once.
// The constant face directions and solid angles fold away once the loops are unrolled.
#ifndef LPV_PROPAGATE_GLSL
#define LPV_PROPAGATE_GLSL

// The coverage of the GV texel `texel` of cascade c (its cell's three lower faces); outside the
// cascade: nothing covered.
vec3 gv_fetch(int c, ivec3 texel) {
    return lpv_inside(texel) ? gv_load(lpv_texel(c, texel)).xyz : vec3(0.0);
}

// The visibility through the 6 faces of a cell, indexed like neighbours: side i is the face whose
// outward normal is neighbour_dir(i). The cell's own texel holds its lower faces, its +X, +Y,
// +Z neighbours' texels its upper ones.
struct CellFaces {
    float visibility[6];
};

CellFaces cell_faces(int c, ivec3 cell, bool occlusion) {
    CellFaces k;
    for (int i = 0; i < 6; ++i) k.visibility[i] = 1.0;
    if (!occlusion) return k;
    vec3 lower = gv_fetch(c, cell);
    for (int a = 0; a < 3; ++a) {
        ivec3 up = cell;
        up[a] += 1;
        k.visibility[2 * a] = gv_visibility(gv_fetch(c, up)[a]);
        k.visibility[2 * a + 1] = gv_visibility(lower[a]);
    }
    return k;
}

// The reprojected VPLs a destination receives, per channel: their total flux (as face_flux gives
// it, 1/pi of the physical flux) and the flux-weighted sum of their normals.
struct Received {
    vec3 total;
    vec3 x, y, z;  // components of sum(flux * normal), per channel
};

Received nothing_received() {
    Received a;
    a.total = vec3(0.0);
    a.x = vec3(0.0);
    a.y = vec3(0.0);
    a.z = vec3(0.0);
    return a;
}

// The band-1 part of a source's intensity <c, sh_dir(w)> in direction w, per channel: the basis'
// (-y, z, -x) order times C1. For the axis vectors it is given, one coefficient each.
vec3 band1_along(vec4 r, vec4 g, vec4 b, vec3 w) {
    vec3 k = LPV_SH_C1 * vec3(-w.y, w.z, -w.x);
    return vec3(dot(r.yzw, k), dot(g.yzw, k), dot(b.yzw, k));
}

// Adds what a source with channels r, g, b sends through neighbour i's 5 faces (`visibility`
// through the face they cross into the destination); returns that flux per channel (physical
// units: pi times face_flux's).
// `compensated`: the source's channels already hold clamp_compensation's factor (precompensated).
//
// The sum over the faces of lpv_math.h's face_flux times reprojection_vector, factored: every
// face's sample and reprojection vectors lie in the plane of d (neighbour_dir) and its tangent
// t (u for sides 1 and 2, v for 3 and 4, + then -): the front's along d, a side's along
// d +- t with one weight for d and one for t (face_sample_dir, reprojection_vector). So the 5
// intensities share the terms along d, u and v, and their flux-weighted vectors sum per axis
// before they are added: 34 operations per channel where the faces one by one made about 60
// (samples/benchmark/main.cpp counts them), which took the compute gather to 0.74-0.89x of its
// time (atrium, 8 propagations, interleaved runs in three blocks). The weights
// (face_sample_weights, reprojection_weights) are scalars: taken as dot products of the
// reference's vectors with d and t, which the compiler did not fold through the step's select,
// they cost 10 % of the time.
vec3 add_neighbour(inout Received a, int i, vec4 r, vec4 g, vec4 b, float visibility, int mode,
                   bool compensated) {
    vec3 sent = vec3(0.0);
#ifdef LPV_DIRECTION_PRESERVING  // the "dp." builds (shaders.cmake), which the node picks for it
    if (mode == LPV_PROPAGATION_DIRECTION_PRESERVING) {
        // The collimated bundles first (beam_split); the diffuse rest takes the faces below.
        BeamSplit sr = beam_split(r), sg = beam_split(g), sb = beam_split(b);
        vec3 flux = vec3(beam_flux(sr, i, visibility), beam_flux(sg, i, visibility),
                         beam_flux(sb, i, visibility));
        a.total += flux;
        a.x += flux * vec3(sr.dir.x, sg.dir.x, sb.dir.x);
        a.y += flux * vec3(sr.dir.y, sg.dir.y, sb.dir.y);
        a.z += flux * vec3(sr.dir.z, sg.dir.z, sb.dir.z);
        sent += flux;
        r = sr.diffuse;
        g = sg.diffuse;
        b = sb.diffuse;
        compensated = false;  // never precompensated (precompensated): the split is not linear
    }
#endif
    vec3 compensation = compensated ? vec3(1.0)
                                    : vec3(clamp_compensation(r, mode), clamp_compensation(g, mode),
                                           clamp_compensation(b, mode));
    compensation *= visibility;
    vec3 d = neighbour_dir(i), u = neighbour_u(i), v = neighbour_v(i);
    vec2 sample_front = face_sample_weights(0, mode), sample_side = face_sample_weights(1, mode);
    vec2 lobe_front = reprojection_weights(0, mode), lobe_side = reprojection_weights(1, mode);
    // The intensities at the 5 faces: front, +u, -u, +v, -v.
    vec3 dc = LPV_SH_C0 * vec3(r.x, g.x, b.x);
    vec3 along_d = band1_along(r, g, b, d);
    vec3 side = dc + sample_side.x * along_d;
    vec3 tu = sample_side.y * band1_along(r, g, b, u);
    vec3 tv = sample_side.y * band1_along(r, g, b, v);
    vec3 front = max(dc + sample_front.x * along_d, vec3(0.0));
    vec3 plus_u = max(side + tu, vec3(0.0)), minus_u = max(side - tu, vec3(0.0));
    vec3 plus_v = max(side + tv, vec3(0.0)), minus_v = max(side - tv, vec3(0.0));
    vec3 sides = (plus_u + minus_u) + (plus_v + minus_v);
    // Their fluxes (face_flux) and flux-weighted reprojection vectors, per axis.
    vec3 k_front = compensation * (face_solid_angle(0) * LPV_INV_PI);
    vec3 k_side = compensation * (face_solid_angle(1) * LPV_INV_PI);
    vec3 flux = k_front * front + k_side * sides;
    vec3 on_d = lobe_front.x * k_front * front + lobe_side.x * k_side * sides;
    vec3 k_t = lobe_side.y * k_side;
    vec3 on_u = k_t * (plus_u - minus_u), on_v = k_t * (plus_v - minus_v);
    a.total += flux;
    a.x += on_d * d.x + on_u * u.x + on_v * v.x;
    a.y += on_d * d.y + on_u * u.y + on_v * v.y;
    a.z += on_d * d.z + on_u * u.z + on_v * v.z;
    return LPV_PI * (sent + flux);
}

// Sum of flux * reprojected_lobe per channel: (C0, -k n.y, k n.z, -k n.x) in the basis'
// (1, -y, z, -x) order, k = reprojection_band1(mode).
void expand(Received a, int mode, inout LpvCell o) {
    float k1 = reprojection_band1(mode);
    o.r = vec4(LPV_SH_COS_C0 * a.total.r, -k1 * a.y.r, k1 * a.z.r, -k1 * a.x.r);
    o.g = vec4(LPV_SH_COS_C0 * a.total.g, -k1 * a.y.g, k1 * a.z.g, -k1 * a.x.g);
    o.b = vec4(LPV_SH_COS_C0 * a.total.b, -k1 * a.y.b, k1 * a.z.b, -k1 * a.x.b);
}

bool cell_is_dark(LpvCell s) {
    return all(equal(s.r, vec4(0.0))) && all(equal(s.g, vec4(0.0))) && all(equal(s.b, vec4(0.0)));
}

// Scatter: what source `s` sends into its neighbour cell + d(i); `faces` are the source's own,
// and the face they share is the source's face on side i.
LpvCell scatter_to(CellFaces faces, int i, LpvCell s) {
    Received a = nothing_received();
    vec3 sent =
        add_neighbour(a, i, s.r, s.g, s.b, faces.visibility[i], lpv_propagation_mode(), false);
    LpvCell o;
    expand(a, lpv_propagation_mode(), o);
    o.m = mask_carry(s.m, luminance_of(sent));
    return o;
}

// A cell's light with each channel times its own clamp_compensation: what the gather forms store
// in the volume the next iteration reads (not in the accumulation), so that each source's factor
// is computed once instead of once per destination. The factor depends only on a channel's
// shape, not its scale, so the reader gets the same flux as from compensating the light itself.
LpvCell precompensated(LpvCell o, int mode) {
#ifdef LPV_DIRECTION_PRESERVING
    if (mode == LPV_PROPAGATION_DIRECTION_PRESERVING) return o;
#endif
    o.r *= clamp_compensation(o.r, mode);
    o.g *= clamp_compensation(o.g, mode);
    o.b *= clamp_compensation(o.b, mode);
    return o;
}

#ifdef LPV_GATHER
// What cell `cell` of cascade c receives from its 6 neighbours in one iteration. The face shared
// with the source at cell - d(i) is this cell's face on side i ^ 1 (the one facing the source).
// `compensated`: the sources were stored precompensated (every iteration's but the injected).
LpvCell gather_cell(int c, ivec3 cell, bool compensated) {
    bool occlusion = (lpv.dims.w & LPV_FLAG_OCCLUSION) != 0u;
    int mode = lpv_propagation_mode();
    CellFaces faces = cell_faces(c, cell, occlusion);
    Received a = nothing_received();
    LpvCell o;
    o.m = vec4(0.0);
    // The cascade's propagation box, read once (lpv_propagates).
    ivec3 box_min = lpv.cascade[c].box_min.xyz, box_max = lpv.cascade[c].box_max.xyz;
    for (int i = 0; i < LPV_NEIGHBOUR_COUNT; ++i) {
        ivec3 source = cell - neighbour_offset(i);
        if (!lpv_box_holds(box_min, box_max, source)) continue;
        LpvCell s = src_load(lpv_texel(c, source));
        if (cell_is_dark(s)) continue;  // early iterations: most of the volume is dark
        vec3 sent =
            add_neighbour(a, i, s.r, s.g, s.b, faces.visibility[i ^ 1], mode, compensated);
        o.m += mask_carry(s.m, luminance_of(sent));
    }
    expand(a, mode, o);
    // Nothing outside the propagation box (a select, not a branch: llvmpipe would run both).
    bool kept = lpv_box_holds(box_min, box_max, cell);
    o.r = kept ? o.r : vec4(0.0);
    o.g = kept ? o.g : vec4(0.0);
    o.b = kept ? o.b : vec4(0.0);
    o.m = kept ? o.m : vec4(0.0);
    return o;
}
#endif

#endif
