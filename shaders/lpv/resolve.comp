#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/gbuffer.glsl"
#include "common/texel.glsl"
#include "lpv/lpv_math.h"
#include "lpv/resolve_read.glsl"
// Resolve: indirect diffuse light at every pixel. The accumulated LPV is read half a cell in
// front of the surface with trilinear weights that leave out the cells behind the surface's plane
// and those beyond the faces that the geometry volume covers (lpv_math.h, resolve_block), in the
// finest cascade that holds it, blended into the next near its border; evaluated against the
// clamped cosine lobe of the reversed normal, masked by the light's emitter normals
// (masked_irradiance): the volumes hold intensity per unit of the cell's cross-section, so that is
// irradiance in W/m^2 whatever the cell size; optionally damped where the light grows against the
// normal (light bleeding through thin walls).
//
// Written for lavapipe as well as GPUs: llvmpipe runs 8 lanes at a time and executes the body of
// every `if`, masked, even when no lane takes it (a uniform condition too), but a loop stops when
// no lane is left in it. So the damping, which reads the volumes a second time, is a separate
// build of this shader (LPV_DAMPING), not a branch on the frame's flag, and the two cascades of a
// blend are read in one loop of one or two trips, not in an `if`. Measured on the atrium at
// 1024x600: 52 ms as branches (every pixel paid for 16 volume fetches), 30 ms now (4 fetches).
//
// At half resolution (LPV_RESOLVE_HALF, Settings::resolve) it resolves the top-left pixel of every
// 2x2 block and writes its irradiance / pi (times the GI intensity), normal and depth in one texel
// (lpv_pack_sample), which resolve_upsample.comp interpolates for every pixel.
//
// With the sky light (LPV_SKY, Settings::sky_light) it adds the sky's irradiance from the sky
// volume, read at the same place and blended between cascades the same way; with more bounces
// (LPV_BOUNCES, Settings::bounces) the later bounces' light, from their own volumes with their
// own emitter mask (one mask for all would let the first bounce's sunlit floors light
// themselves again wherever the later bounces' emitters, which face every way, dilute it).

layout(local_size_x = 8, local_size_y = 8) in;
#ifndef LPV_RESOLVE_HALF
layout(binding = 1) uniform sampler2D gbuffer_albedo;
#endif
layout(binding = 2) uniform sampler2D gbuffer_normal;
layout(binding = 3) uniform sampler2D gbuffer_depth;
layout(binding = 4) uniform sampler3D acc_r;
layout(binding = 5) uniform sampler3D acc_g;
layout(binding = 6) uniform sampler3D acc_b;
layout(binding = 7) uniform sampler3D acc_m;
// The geometry volume's face coverage and its blockers' positions (occlusion-aware
// interpolation, resolve_block_coordinate).
layout(binding = 14) uniform sampler3D gv;
layout(binding = 15) uniform sampler3D gv_offset;
#ifdef LPV_SKY
// Settings::sky_light: the sky's light per unit of its radiance (sky_visibility.comp).
layout(binding = 9) uniform sampler3D sky_volume;
#endif
#ifdef LPV_BOUNCES
// Settings::bounces > 1: the later bounces' accumulated light, masked by their own emitters.
layout(binding = 10) uniform sampler3D bounces_r;
layout(binding = 11) uniform sampler3D bounces_g;
layout(binding = 12) uniform sampler3D bounces_b;
layout(binding = 13) uniform sampler3D bounces_m;
#endif
#ifdef LPV_RESOLVE_HALF
layout(binding = 8, rgba32ui) uniform writeonly uimage2D out_samples;
#else
layout(binding = 8, rgba16f) uniform writeonly image2D out_indirect;
#endif

// Irradiance (W/m^2 per channel) from cascade c at world position p for normal n.
vec3 cascade_irradiance(int c, vec3 p, vec3 n) {
    vec3 q = lpv_resolve_coordinate(c, p, n, gv, gv_offset);
    vec3 uvw = lpv_volume_uvw(c, q);
#ifdef LPV_FLOOR
    // Settings::floor_volumes: acc_* hold the whole light in their first half along X and the
    // floors' (every emitter's but those facing up) in the second, and a receiver facing up
    // reads the second (lpv_math.h, is_floor). One fetch per volume either way: llvmpipe would
    // run both sides of a choice between two sets of fetches, or both loops of one trip each.
    float half_width = float(lpv_n() * lpv_cascades());
    vec3 light_uvw = vec3((uvw.x * half_width + (is_floor(n) ? half_width : 0.0)) /
                              (2.0 * half_width),
                          uvw.y, uvw.z);
#else
    vec3 light_uvw = uvw;
#endif
    LpvCell v;
    v.r = texture(acc_r, light_uvw);
    v.g = texture(acc_g, light_uvw);
    v.b = texture(acc_b, light_uvw);
    v.m = texture(acc_m, light_uvw);
    bool mask = (lpv.dims.w & LPV_FLAG_EMITTER_MASK) != 0u;
    vec3 e = cell_irradiance(v, n, mask);
#ifdef LPV_BOUNCES
    LpvCell later;
    later.r = texture(bounces_r, uvw);
    later.g = texture(bounces_g, uvw);
    later.b = texture(bounces_b, uvw);
    later.m = texture(bounces_m, uvw);
    e += cell_irradiance(later, n, mask);
#endif
#ifdef LPV_SKY
    // The sky's light arrives from the sky, not from emitters: the plain clamped cosine.
    e += lpv.sky.rgb * irradiance(texture(sky_volume, uvw), n);
#endif
    return e;
}

vec3 lpv_irradiance(vec3 p, vec3 n) {
    // The finest cascade that holds p a cell away from its border (the trilinear footprint).
    int count = lpv_cascades(), c = 0;
    float inside = lpv_inside_cells(0, p);
    while (inside < 1.0 && ++c < count) inside = lpv_inside_cells(c, p);
    if (c == count) return vec3(0.0);
    // Blend into the next cascade over the last 2 cells before the border.
    int last = (c + 1 < count && inside < 3.0) ? c + 1 : c;
    float weight = last > c ? (inside - 1.0) / 2.0 : 1.0;  // cascade c's
    vec3 e = vec3(0.0);
    for (int k = c; k <= last; ++k) {
        e += (k == c ? weight : 1.0 - weight) * cascade_irradiance(k, p, n);
    }
    return e;
}

void main() {
#ifdef LPV_RESOLVE_HALF
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = ivec2(lpv.resolution.xy);
    if (any(greaterThanEqual(q, (size + 1) / 2))) return;
    ivec2 px = min(2 * q, size - 1);
#else
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(px, ivec2(lpv.resolution.xy)))) return;
#endif
    float depth = texel_at(gbuffer_depth, px).r;
    if (!lpv_drawn(depth)) {  // nothing drawn there
#ifdef LPV_RESOLVE_HALF
        imageStore(out_samples, q, lpv_pack_sample(vec3(0.0), false, vec3(0.0), depth));
#else
        imageStore(out_indirect, px, vec4(0.0, 0.0, 0.0, 1.0));
#endif
        return;
    }
    vec3 p = lpv_world_position(px, depth);
    vec3 n = normalize(texel_at(gbuffer_normal, px).xyz);
    vec3 e = lpv_irradiance(p, n);
#ifdef LPV_DAMPING
    // Half a cell in front of the surface the light arriving at it should be at least as
    // strong as at the surface; if it is weaker, part of what we see leaked from behind.
    float s = lpv.cascade[0].origin_cell.w;
    for (int c = 0; c < lpv_cascades(); ++c) {
        if (lpv_inside_cells(c, p) >= 1.0) {
            s = lpv.cascade[c].origin_cell.w;
            break;
        }
    }
    vec3 ahead = lpv_irradiance(p + 0.5 * s * n, n);
    vec3 ratio = clamp(ahead / max(e, vec3(1e-12)), vec3(0.0), vec3(1.0));
    e *= ratio;
#endif
#ifdef LPV_RESOLVE_HALF
    // Irradiance / pi, the radiance of a white surface under it: whatever the frame's 16-bit
    // floats hold as light, the sample holds (irradiance itself overflowed them from 65504
    // W/m^2, which a sun of eng::scene::kMaxIrradiance or an emitter of kMaxEmission passes).
    imageStore(out_samples, q, lpv_pack_sample(e * (lpv.params.x * LPV_INV_PI), true, n, depth));
#else
    vec4 albedo = texel_at(gbuffer_albedo, px);
    vec3 indirect = albedo.rgb * (1.0 - albedo.a) * LPV_INV_PI * e * lpv.params.x;
    imageStore(out_indirect, px, vec4(indirect, 1.0));
#endif
}
