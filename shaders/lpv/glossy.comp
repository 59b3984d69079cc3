#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/gbuffer.glsl"
#include "common/texel.glsl"
#include "lpv/glossy.glsl"
#include "lpv/lpv_math.h"
#include "lpv/resolve_read.glsl"
// Glossy reflections (Settings::glossy): the LPV's light seen along every glossy pixel's
// reflected view ray, added to the indirect layer.
//
// A ray walks the cascades cell by cell from face to face, starting past the face that the
// surface itself covers, in the finest cascade that holds it (on to the next where it nears the
// border). Every face it crosses passes 1 - coverage of the light (the geometry volume, as
// propagation uses it), so the transmittance T falls where the ray meets geometry, and what it
// loses there is the weight of that hit. The light is read once, at the hits' weighted mean (a
// point on the blocking faces, with their mean normal N), in the finest cascade holding it:
//  - half a cell in front of it, with the resolve's occlusion-aware trilinear read
//    (lpv/resolve_read.glsl: no weight on cells beyond the geometry volume's blockers), and
//    at least half a cell in front of the reflecting surface;
//  - the intensity travelling back along the ray, through the lobe's first moment;
//  - divided by the blocking surface's projected area (the cosine between the ray and N, at
//    least 1/4): the volumes hold intensity per unit of cross-section, so a wall seen obliquely
//    would look darker than it is;
//  - times the share of the cell's light sent by emitters facing like N (the emitter mask): a
//    wall in shadow next to a lit one has the lit one's light passing by, which it does not
//    reflect.
// What passes every face leaves the coarsest cascade and sees the sky (lpv.sky: zero without
// the sky light).
//
// Roughness widens the reflected lobe: a Phong lobe around the mirror direction R of exponent
// s = (2 / alpha^2 - 2) / 4 (alpha = roughness^2, the GGX width; a quarter of the Blinn-Phong
// exponent, the reflected direction turning twice as fast as the half vector). Its first moment
// (s + 1) / (s + 2) scales the linear SH band of the read. Where the lobe is wider than 5
// degrees (to half intensity), two rays, half that angle either side of R in the plane of R and
// the normal, share the pixel: where the lobe straddles an edge (a wall's top seen in the floor)
// part of it sees the wall and part the sky. Measured on the truth kit's gallery (README.md,
// Extensions): one ray 0.71, two 0.74 of correlation; walking or reading in coarser cascades as
// the cone widens scored 0.55-0.70, their hits half a coarse cell off the wall.
//
// The reflectance is Schlick's Fresnel with the roughness-aware grazing term (f0: 0.04, a
// metal's base colour), times lpv_specular_fade: roughness 1 is Lambert in this engine (the
// direct shading's specular fades out there too), so the truth kit's Lambert scenes get nothing.
//
// At the resolve's resolution (Settings::resolve): with LPV_GLOSSY_HALF one pixel of every 2x2
// block walks and stores the light its lobe gathers (lpv_pack_sample, "not drawn" without a
// lobe), which resolve_upsample.comp (LPV_UPSAMPLE_GLOSSY) interpolates and multiplies by each
// pixel's own reflectance.
//
// Written for lavapipe: the walk is one loop whose trips fetch one geometry-volume texel; the
// light is read after it (four fetches), not at every step, and pixels without a glossy lobe
// leave before the loop.

layout(local_size_x = 8, local_size_y = 8) in;
#ifndef LPV_GLOSSY_HALF
layout(binding = 1) uniform sampler2D gbuffer_albedo;
#endif
layout(binding = 2) uniform sampler2D gbuffer_normal;
layout(binding = 3) uniform sampler2D gbuffer_depth;
layout(binding = 4) uniform sampler3D acc_r;
layout(binding = 5) uniform sampler3D acc_g;
layout(binding = 6) uniform sampler3D acc_b;
layout(binding = 7) uniform sampler3D gv;
#ifdef LPV_GLOSSY_HALF
layout(binding = 8, rgba32ui) uniform writeonly uimage2D out_samples;
#else
layout(binding = 8, rgba16f) uniform image2D indirect;
#endif
layout(binding = 9) uniform sampler3D acc_m;
layout(binding = 10) uniform sampler3D gv_offset;

// Faces crossed: a diagonal through a cascade of the default 32^3 crosses 3 x 32, and the walk
// rarely crosses more than two cascades before it meets geometry (a longer walk ends there, as
// if it saw the sky).
const int LPV_GLOSSY_MAX_STEPS = 256;
// The lobe's half-intensity angle above which two rays share a pixel (5 degrees: roughness
// above about 0.25).
const float LPV_GLOSSY_TWO_RAYS = 0.0873;
// A walk ends when this little of the light can still pass.
const float LPV_GLOSSY_MIN_T = 0.02;

// The geometry-volume texel of cell k of cascade c (no blockers outside the grid).
vec3 gv_face_coverage(int c, ivec3 k) {
    return lpv_inside(k) ? texel_at(gv, lpv_texel(c, k)).xyz : vec3(0.0);
}

// The finest cascade, from c on, that holds p a cell away from its border; lpv_cascades() if
// none does.
int cascade_holding(int c, vec3 p) {
    while (c < lpv_cascades() && lpv_inside_cells(c, p) < 1.0) ++c;
    return c;
}

// The light travelling along direction w (unit) at the volume's continuous cell coordinate q of
// cascade c, seen through a lobe whose linear band is scaled by g1.
vec3 lobe_radiance(int c, vec3 q, vec3 w, float g1) {
    vec3 uvw = lpv_volume_uvw(c, q);
    vec4 k = sh_dir(w) * vec4(1.0, g1, g1, g1);
    return max(vec3(0.0), vec3(dot(texture(acc_r, uvw), k), dot(texture(acc_g, uvw), k),
                               dot(texture(acc_b, uvw), k)));
}

// The light reaching p (on a surface of normal n) along -r: the walk to the first geometry, then
// the read there. A glossy lobe's first moment g1 scales the read's linear band.
vec3 reflected_light(vec3 p, vec3 n, vec3 r, float g1) {
    int c = cascade_holding(0, p);
    if (c == lpv_cascades()) return vec3(0.0);
    float cell = lpv.cascade[c].origin_cell.w;
    // Past the face that the surface itself covers (within half a cell of it along the normal's
    // dominant axis).
    vec3 start = p + (0.51 * cell / max(abs(n.x), max(abs(n.y), abs(n.z)))) * n;
    // A cell-by-cell walk (Amanatides and Woo) from face to face: t is the distance along r
    // from start; at every face crossed, the geometry volume's coverage of that face.
    ivec3 dir = ivec3(sign(r));
    vec3 inv = 1.0 / max(abs(r), vec3(1e-6));
    float t = 0.0;
    float T = 1.0;  // transmittance so far
    vec3 hit = vec3(0.0), hit_normal = vec3(0.0);
    float hit_weight = 0.0;
    ivec3 k;
    vec3 t_max, t_delta;
    bool enter = true;  // (re)start the walk in cascade c at distance t
    for (int step = 0; step < LPV_GLOSSY_MAX_STEPS && T > LPV_GLOSSY_MIN_T; ++step) {
        if (enter) {
            vec3 u = (start + t * r - lpv.cascade[c].origin_cell.xyz) / cell;
            k = ivec3(floor(u));
            // Distance to the next face on each axis, and between faces.
            vec3 to_face = mix(u - vec3(k), vec3(k) + 1.0 - u, greaterThan(vec3(dir), vec3(0.0)));
            t_max = t + to_face * cell * inv;
            t_delta = cell * inv;
            enter = false;
        }
        // The nearest face: its axis.
        vec3 m = t_max.x <= min(t_max.y, t_max.z) ? vec3(1.0, 0.0, 0.0)
                 : t_max.y <= t_max.z             ? vec3(0.0, 1.0, 0.0)
                                                  : vec3(0.0, 0.0, 1.0);
        t = dot(t_max, m);
        ivec3 next = k + ivec3(m) * dir;
        // The face crossed is the lower face, on that axis, of the cell above it.
        float coverage = clamp(dot(gv_face_coverage(c, max(next, k)), m), 0.0, 1.0);
        float w = T * coverage;
        hit += w * (start + t * r);
        hit_normal -= w * m * vec3(dir);
        hit_weight += w;
        T -= w;
        k = next;
        t_max += m * t_delta;
        // On to the next, coarser cascade where the walk nears this one's border.
        if (any(lessThan(k, ivec3(1))) || any(greaterThan(k, ivec3(lpv_n() - 2)))) {
            c = cascade_holding(c + 1, start + t * r);
            if (c == lpv_cascades()) break;
            cell = lpv.cascade[c].origin_cell.w;
            enter = true;
        }
    }
    vec3 light = T * lpv.sky.rgb;  // what passed every face (with the sky light: the sky)
    vec3 at = hit / max(hit_weight, 1e-6);
    int ch = cascade_holding(0, at);
    if (hit_weight > 1e-4 && ch < lpv_cascades()) {
        vec3 nh = length(hit_normal) > 0.0 ? normalize(hit_normal) : -r;
        float s = lpv.cascade[ch].origin_cell.w;
        // Where the ray meets geometry near the reflecting surface (a wall's foot seen in the
        // floor), read at least half a cell in front of that surface too: the cells behind its
        // plane hold the light of its other side.
        at += max(0.0, 0.5 * s - dot(at - p, n)) * n;
        vec3 q = lpv_resolve_coordinate(ch, at, nh, gv, gv_offset);
        // The share of the cell's light that its emitters facing like the hit surface sent:
        // the light of other surfaces passing by is not what this one reflects.
        vec4 mask = texture(acc_m, lpv_volume_uvw(ch, q));
        float own = mask.w > 0.0 ? clamp(dot(mask.xyz, nh) / mask.w, 0.0, 1.0) : 0.0;
        float projected = max(dot(-r, nh), 0.25);
        light += (own * hit_weight / projected) * lobe_radiance(ch, q, -r, g1);
    }
    return light;
}

// The light a glossy lobe of this roughness around the mirror direction of the view from p
// (normal n) gathers, per unit of reflectance; zero for a surface without a lobe or facing away.
vec3 glossy_light(vec3 p, vec3 n, float roughness) {
    vec3 v = normalize(lpv.camera_position.xyz - p);
    if (dot(n, v) <= 0.0) return vec3(0.0);
    vec3 r = reflect(-v, n);
    float alpha = max(roughness * roughness, 1e-3);
    float s = max((2.0 / (alpha * alpha) - 2.0) * 0.25, 0.0);
    float g1 = (s + 1.0) / (s + 2.0);
    // Two rays, half the lobe's half-intensity angle either side of r in the plane of r and n;
    // a ray below the surface sees nothing (the part of the lobe lost to masking). A lobe
    // narrower than LPV_GLOSSY_TWO_RAYS takes one ray: its edges are as sharp as the cells show
    // them anyway.
    float lobe = acos(s > 0.0 ? pow(0.5, 1.0 / s) : 0.0);
    int rays = lobe > LPV_GLOSSY_TWO_RAYS ? 2 : 1;
    float half_angle = rays == 2 ? 0.5 * lobe : 0.0;
    vec3 b = n - dot(n, r) * r;
    b = dot(b, b) > 1e-8 ? normalize(b) : vec3(0.0);
    vec3 light = vec3(0.0);
    for (int i = 0; i < rays; ++i) {
        vec3 ri = cos(half_angle) * r + (i == 0 ? 1.0 : -1.0) * sin(half_angle) * b;
        if (dot(ri, n) > 0.0) light += reflected_light(p, n, ri, g1) / float(rays);
    }
    return light * lpv.params.x;
}

void main() {
#ifdef LPV_GLOSSY_HALF
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = ivec2(lpv.resolution.xy);
    if (any(greaterThanEqual(q, (size + 1) / 2))) return;
    ivec2 px = min(2 * q, size - 1);
#else
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(px, ivec2(lpv.resolution.xy)))) return;
#endif
    float depth = texel_at(gbuffer_depth, px).r;
    vec4 normal = texel_at(gbuffer_normal, px);
    float roughness = clamp(normal.w, 0.0, 1.0);
    bool lobe = lpv_drawn(depth) && lpv_specular_fade(roughness) > 0.0;
#ifdef LPV_GLOSSY_HALF
    // A sample without a lobe is one that no pixel interpolates ("not drawn").
    if (!lobe) {
        imageStore(out_samples, q, lpv_pack_sample(vec3(0.0), false, vec3(0.0), depth));
        return;
    }
    vec3 p = lpv_world_position(px, depth);
    vec3 n = normalize(normal.xyz);
    imageStore(out_samples, q, lpv_pack_sample(glossy_light(p, n, roughness), true, n, depth));
#else
    if (!lobe) return;
    vec3 p = lpv_world_position(px, depth);
    vec3 n = normalize(normal.xyz);
    vec3 glossy = lpv_glossy_reflectance(texel_at(gbuffer_albedo, px), p, n, roughness) *
                  glossy_light(p, n, roughness);
    imageStore(indirect, px, imageLoad(indirect, px) + vec4(glossy, 0.0));
#endif
}
