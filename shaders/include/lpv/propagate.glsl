// Per-cell propagation logic of every propagation shader (compute gather and scatter, graphics
// gather fragment and scatter geometry shader), written once. Include after lpv/frame.glsl and
// lpv/lpv_math.h, having defined
//   vec4 gv_load(ivec3 texel)       a GV texel (texelFetch of a sampler, or imageLoad)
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

// Adds what a source with channels r, g, b sends through neighbour i's 5 faces (`visibility`
// through the face they cross into the destination); returns that flux per channel (physical
// units: pi times face_flux's).
// `compensated`: the source's channels already hold clamp_compensation's factor (precompensated).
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
    for (int f = 0; f < LPV_FACE_COUNT; ++f) {
        vec4 basis = sh_dir(face_sample_dir(i, f, mode));
        float factor = face_solid_angle(f) * LPV_INV_PI;
        vec3 intensity = max(vec3(dot(r, basis), dot(g, basis), dot(b, basis)), vec3(0.0));
        vec3 flux = factor * intensity * compensation;
        vec3 n = reprojection_vector(i, f, mode);
        a.total += flux;
        a.x += flux * n.x;
        a.y += flux * n.y;
        a.z += flux * n.z;
        sent += flux;
    }
    return LPV_PI * sent;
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
    for (int i = 0; i < LPV_NEIGHBOUR_COUNT; ++i) {
        ivec3 source = cell - neighbour_offset(i);
        if (!lpv_inside(source)) continue;
        LpvCell s = src_load(lpv_texel(c, source));
        if (cell_is_dark(s)) continue;  // early iterations: most of the volume is dark
        vec3 sent =
            add_neighbour(a, i, s.r, s.g, s.b, faces.visibility[i ^ 1], mode, compensated);
        o.m += mask_carry(s.m, luminance_of(sent));
    }
    expand(a, mode, o);
    return o;
}
#endif

#endif
