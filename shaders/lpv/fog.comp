#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/gbuffer.glsl"
#include "lpv/lpv_math.h"
// Fog (Settings::fog): a homogeneous medium of extinction sigma (1/m) and albedo 1, scattering
// evenly in every direction. Along a pixel's view ray, at distance t, it scatters towards the
// camera J = (E_sun V + phi) / (4 pi) per unit of sigma: E_sun the sun's irradiance, V its
// visibility (lpv.sun), phi the LPV light's fluence (the integral of its intensity over the
// sphere, LPV_DC_TO_FLUX times the DC coefficient: the volumes hold intensity per unit area).
// The frame becomes
//     frame e^(-sigma d) + sum over the ray's segments of J (e^(-sigma t0) - e^(-sigma t1)),
// d the distance to the surface (the background: infinitely far), the segments LPV_FOG_STEPS
// equal ones up to where the ray leaves the coarsest cascade or meets the surface, each with J
// at its middle, from the finest cascade there. Past the cascades the fog gets no light.

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D frame_in;
layout(binding = 3) uniform sampler2D gbuffer_depth;
layout(binding = 4) uniform sampler3D acc_r;
layout(binding = 5) uniform sampler3D acc_g;
layout(binding = 6) uniform sampler3D acc_b;
layout(binding = 7) uniform sampler3D sun_volume;
layout(binding = 8, rgba16f) uniform writeonly image2D frame_out;

const int LPV_FOG_STEPS = 24;

// Where the ray p + t d leaves cascade c's box (t >= 0; for a ray that misses it, some t of no
// use, where the march finds no cascade).
float exit_distance(int c, vec3 p, vec3 d) {
    vec3 lo = lpv.cascade[c].origin_cell.xyz;
    vec3 hi = lo + float(lpv_n()) * lpv.cascade[c].origin_cell.w;
    vec3 inv = 1.0 / d;
    vec3 t0 = (lo - p) * inv, t1 = (hi - p) * inv;
    vec3 far = max(t0, t1);
    return max(0.0, min(far.x, min(far.y, far.z)));
}

void main() {
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(px, ivec2(lpv.resolution.xy)))) return;
    float depth = texelFetch(gbuffer_depth, px, 0).r;
    bool drawn = lpv_drawn(depth);
    bool reversed = (lpv.dims.w & LPV_FLAG_REVERSED_DEPTH) != 0u;
    vec3 camera = lpv.camera_position.xyz;
    // A point on the ray: the surface, or the far plane's point for the background.
    vec3 target = lpv_world_position(px, drawn ? depth : (reversed ? 0.0 : 1.0));
    vec3 dir = normalize(target - camera);
    float sigma = lpv.fog.x;
    float surface = drawn ? distance(target, camera) : 1e30;
    int count = lpv_cascades();
    float reach = 0.0;
    for (int c = 0; c < count; ++c) reach = max(reach, exit_distance(c, camera, dir));
    float end = min(surface, reach);
    float dt = end / float(LPV_FOG_STEPS);
    vec3 sun = lpv.sun_irradiance.rgb * lpv.fog.y;  // W/m^2
    vec3 light = vec3(0.0);
    float before = 1.0;
    for (int i = 0; i < LPV_FOG_STEPS; ++i) {
        vec3 x = camera + dir * ((float(i) + 0.5) * dt);
        int c = 0;
        while (c + 1 < count && lpv_inside_cells(c, x) < 1.0) ++c;
        float n = float(lpv_n());
        vec3 q = (x - lpv.cascade[c].origin_cell.xyz) / lpv.cascade[c].origin_cell.w;
        vec3 uvw = lpv_volume_uvw(c, clamp(q, vec3(0.5), vec3(n - 0.5)));
        vec3 fluence = LPV_DC_TO_FLUX * lpv.params.x *
                       max(vec3(texture(acc_r, uvw).x, texture(acc_g, uvw).x, texture(acc_b, uvw).x),
                           vec3(0.0));
        float visible = texture(sun_volume, uvw).x;
        // Outside every cascade (a camera outside them: they stay over the scene) no light.
        float held = lpv_inside_cells(c, x) >= 0.0 ? 1.0 : 0.0;
        float after = exp(-sigma * float(i + 1) * dt);
        light += held * (sun * visible + fluence) * (0.25 * LPV_INV_PI) * (before - after);
        before = after;
    }
    vec3 frame = texelFetch(frame_in, px, 0).rgb;
    float through = drawn ? exp(-sigma * surface) : 0.0;
    imageStore(frame_out, px, vec4(frame * through + light, 1.0));
}
