#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/gbuffer.glsl"
#include "common/texel.glsl"
#include "lpv/lpv_math.h"
// Fog (Settings::fog): a homogeneous medium of extinction sigma (1/m) and albedo 1, scattering
// evenly in every direction. Along a pixel's view ray, at distance t, it scatters towards the
// camera J = (E_sun V + phi) / (4 pi) per unit of sigma: E_sun the sun's irradiance, V its
// visibility (in lpv.fog.source), phi the LPV light's fluence (the integral of its intensity
// over the sphere, LPV_DC_TO_FLUX times the DC coefficient: the volumes hold intensity per unit
// area). The frame becomes
//     frame e^(-sigma d) + sum over the ray's segments of J (e^(-sigma t0) - e^(-sigma t1)),
// d the distance to the surface (the background: infinitely far), the segments LPV_FOG_STEPS
// equal ones up to where the ray leaves the coarsest cascade or meets the surface, each with J
// at its middle, from the finest cascade there. Past the cascades the fog gets no light.
//
// At half resolution (Settings::resolve, the default) the march runs at one pixel of every 2x2
// block (LPV_FOG_HALF) and stores the mean source along its ray, S = light / (1 - e^(-sigma end)),
// end where the march ends, with that end; every pixel (LPV_FOG_UPSAMPLE) then takes S from the
// 4 samples around it, bilinear and weighted by how close their ends are to its own, and
// computes its own end and transmittance: frame e^(-sigma d) + S (1 - e^(-sigma end)). In a
// homogeneous medium S changes slowly across the image where the light does, so the
// interpolation keeps the exact attenuation of every pixel.

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 3) uniform sampler2D gbuffer_depth;
#ifdef LPV_FOG_UPSAMPLE
layout(binding = 1) uniform sampler2D frame_in;
// S (rgb) and end (a) of every 2x2 block, as a storage image: on llvmpipe a texelFetch goes
// through the whole sampling path (resolve_upsample.comp reads its samples the same way).
layout(binding = 4, rgba16f) uniform readonly image2D samples;
layout(binding = 8, rgba16f) uniform writeonly image2D frame_out;
#else
// rgb: the LPV light's DC coefficients, a: the sun's visibility (fog_source.comp).
layout(binding = 4) uniform sampler3D fog_source;
#ifdef LPV_FOG_HALF
layout(binding = 8, rgba16f) uniform writeonly image2D out_samples;
#else
layout(binding = 1) uniform sampler2D frame_in;
layout(binding = 8, rgba16f) uniform writeonly image2D frame_out;
#endif
#endif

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

// Pixel px's view ray: its direction, the surface's distance (1e30 for the background) and where
// the march ends (the surface, or where the ray leaves the coarsest cascade).
struct FogRay {
    vec3 dir;
    float surface, end;
    bool drawn;
};
FogRay fog_ray(ivec2 px) {
    float depth = texel_at(gbuffer_depth, px).r;
    FogRay r;
    r.drawn = lpv_drawn(depth);
    bool reversed = (lpv.dims.w & LPV_FLAG_REVERSED_DEPTH) != 0u;
    vec3 camera = lpv.camera_position.xyz;
    // A point on the ray: the surface, or the far plane's point for the background.
    vec3 target = lpv_world_position(px, r.drawn ? depth : (reversed ? 0.0 : 1.0));
    r.dir = normalize(target - camera);
    r.surface = r.drawn ? distance(target, camera) : 1e30;
    float reach = 0.0;
    for (int c = 0; c < lpv_cascades(); ++c) reach = max(reach, exit_distance(c, camera, r.dir));
    r.end = min(r.surface, reach);
    return r;
}

#ifndef LPV_FOG_UPSAMPLE
// What the fog scatters towards the camera along the ray up to its end.
vec3 in_scattered(FogRay r) {
    vec3 camera = lpv.camera_position.xyz;
    float sigma = lpv.fog.x;
    int count = lpv_cascades();
    float dt = r.end / float(LPV_FOG_STEPS);
    vec3 sun = lpv.sun_irradiance.rgb * lpv.fog.y;  // W/m^2
    vec3 light = vec3(0.0);
    float before = 1.0;
    for (int i = 0; i < LPV_FOG_STEPS; ++i) {
        vec3 x = camera + r.dir * ((float(i) + 0.5) * dt);
        int c = 0;
        while (c + 1 < count && lpv_inside_cells(c, x) < 1.0) ++c;
        float n = float(lpv_n());
        vec3 q = (x - lpv.cascade[c].origin_cell.xyz) / lpv.cascade[c].origin_cell.w;
        vec3 uvw = lpv_volume_uvw(c, clamp(q, vec3(0.5), vec3(n - 0.5)));
        vec4 source = texture(fog_source, uvw);
        vec3 fluence = LPV_DC_TO_FLUX * lpv.params.x * max(source.rgb, vec3(0.0));
        float visible = source.a;
        // Outside every cascade (a camera outside them: they stay over the scene) no light.
        float held = lpv_inside_cells(c, x) >= 0.0 ? 1.0 : 0.0;
        float after = exp(-sigma * float(i + 1) * dt);
        light += held * (sun * visible + fluence) * (0.25 * LPV_INV_PI) * (before - after);
        before = after;
    }
    return light;
}
#endif

void main() {
#ifdef LPV_FOG_HALF
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = ivec2(lpv.resolution.xy);
    if (any(greaterThanEqual(q, (size + 1) / 2))) return;
    FogRay r = fog_ray(min(2 * q, size - 1));
    float scattered = 1.0 - exp(-lpv.fog.x * r.end);
    vec3 source = scattered > 1e-6 ? in_scattered(r) / scattered : vec3(0.0);
    imageStore(out_samples, q, vec4(source, r.end));
#else
    ivec2 px = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(px, ivec2(lpv.resolution.xy)))) return;
    FogRay r = fog_ray(px);
    float sigma = lpv.fog.x;
#ifdef LPV_FOG_UPSAMPLE
    // The 4 samples around the pixel (block corners at 2q), bilinear, weighted by how close
    // their ends are to this pixel's (a sample across a depth step holds another ray's light).
    ivec2 half_size = (ivec2(lpv.resolution.xy) + 1) / 2;
    vec2 f = vec2(px) * 0.5;
    ivec2 q0 = ivec2(floor(f));
    vec2 t = f - vec2(q0);
    vec3 sum = vec3(0.0), best = vec3(0.0);
    float weight = 0.0, closest = 1e30;
    for (int j = 0; j < 4; ++j) {
        ivec2 o = ivec2(j & 1, j >> 1);
        vec4 s = imageLoad(samples, min(q0 + o, half_size - 1));
        float gap = abs(s.a - r.end) / max(0.05 * r.end, 1e-3);
        float near = 1.0 / (1.0 + gap * gap);
        vec2 b = mix(1.0 - t, t, vec2(o));
        float w = b.x * b.y * near * near;
        sum += w * s.rgb;
        weight += w;
        if (abs(s.a - r.end) < closest) {
            closest = abs(s.a - r.end);
            best = s.rgb;
        }
    }
    vec3 light = (weight > 1e-4 ? sum / weight : best) * (1.0 - exp(-sigma * r.end));
#else
    vec3 light = in_scattered(r);
#endif
    vec3 frame = texel_at(frame_in, px).rgb;
    float through = r.drawn ? exp(-sigma * r.surface) : 0.0;
    imageStore(frame_out, px, vec4(frame * through + light, 1.0));
#endif
}
