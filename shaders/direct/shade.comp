#version 460
#extension GL_GOOGLE_include_directive : require
#include "direct/frame.glsl"
#include "common/texel.glsl"
// Direct sunlight: Blinn-Phong with cascaded shadow maps (PCF over hardware-filtered compares).
// Radiance units: a white Lambert surface facing the sun has radiance irradiance / pi.

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D gbuffer_albedo;
layout(binding = 2) uniform sampler2D gbuffer_normal;
layout(binding = 3) uniform sampler2D gbuffer_depth;
layout(binding = 4) uniform sampler2DArrayShadow shadow_map;
layout(binding = 5, rgba16f) uniform writeonly image2D out_direct;
#ifdef DIRECT_EMISSION
// What the surface emits (gbuffer.frag): radiance towards the camera, added to the sun's.
layout(binding = 6) uniform sampler2D gbuffer_emission;
#endif

const float PI = 3.14159265358979;

float shadow_factor(vec3 world, vec3 n, float view_depth) {
    // The cascade c: how many of the first count - 1 end before the point (they are in order),
    // and its texel size, computed with vector compares and selects, not a loop and reads at a
    // per-invocation index: llvmpipe runs such a loop to its longest trip and reads a uniform at
    // a per-invocation index invocation by invocation. Only the cascade's matrix is still read
    // so (selecting it from all of them cost more). With the PCF below, direct.shade 55 -> 34
    // ms (lavapipe, atrium 1024x600), the image the same to 1/255.
    int count = int(frame.shadow_params.x);
    // (cascade_far[1].w is never read: at most 7 boundaries between 8 cascades.)
    bvec4 lo = greaterThan(vec4(view_depth), frame.cascade_far[0]);
    bvec4 hi = greaterThan(vec4(view_depth), frame.cascade_far[1]);
    vec4 first = vec4(lo) * vec4(lessThan(vec4(0.0, 1.0, 2.0, 3.0), vec4(float(count - 1))));
    vec4 second = vec4(hi) * vec4(lessThan(vec4(4.0, 5.0, 6.0, 7.0), vec4(float(count - 1))));
    int c = int(dot(first, vec4(1.0)) + dot(second, vec4(1.0)));
    // Normal offset against acne, scaled by the cascade's texel size.
    float texel = dot(vec4(equal(ivec4(0, 1, 2, 3), ivec4(c))), frame.cascade_texel[0]) +
                  dot(vec4(equal(ivec4(4, 5, 6, 7), ivec4(c))), frame.cascade_texel[1]);
    vec3 p = world + n * texel * frame.shadow_params.z;
    vec4 clip = frame.cascade_view_proj[c] * vec4(p, 1.0);
    vec3 ndc = clip.xyz / clip.w;
    vec2 uv = ndc.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || ndc.z > 1.0) return 1.0;
    // The PCF of radius r: the (2r+1)^2 bilinear compares at whole-texel offsets -r..r around
    // the point, evaluated exactly with (r+1)^2 of them. Along an axis those compares weight the
    // 2r+2 texels from floor(t) - r (t: the point in texels, f its fraction) by 1 - f, 1, ..., 1,
    // f; each pair of neighbouring texels is one bilinear compare placed between them at the
    // ratio of their weights, weighted by their sum: 4 fetches instead of 9 at the default
    // radius 1, the same filter up to the sampler's weight precision.
    int r = int(frame.shadow_params.w);
    float size = 1.0 / frame.shadow_params.y;
    vec2 t = uv * size - 0.5;
    vec2 base = floor(t);
    vec2 f = t - base;
    float sum = 0.0;
    for (int j = 0; j <= r; ++j) {
        // Texels base.y - r + 2j and the next: weights (1 - f or 1, 1 or f).
        float wy0 = j == 0 ? 1.0 - f.y : 1.0, wy1 = j == r ? f.y : 1.0;
        float y = base.y - float(r) + 2.0 * float(j) + 0.5 + wy1 / (wy0 + wy1);
        for (int i = 0; i <= r; ++i) {
            float wx0 = i == 0 ? 1.0 - f.x : 1.0, wx1 = i == r ? f.x : 1.0;
            float x = base.x - float(r) + 2.0 * float(i) + 0.5 + wx1 / (wx0 + wx1);
            sum += (wx0 + wx1) * (wy0 + wy1) *
                   texture(shadow_map, vec4(vec2(x, y) / size, float(c), ndc.z));
        }
    }
    float taps = float(2 * r + 1);
    return sum / (taps * taps);
}

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, ivec2(frame.resolution.xy)))) return;
    float depth = texel_at(gbuffer_depth, p).r;
    if (depth >= 1.0) {
        imageStore(out_direct, p, vec4(0.0, 0.0, 0.0, 1.0));  // background: black sky
        return;
    }
    vec2 uv = (vec2(p) + 0.5) / vec2(frame.resolution.xy);
    vec3 world = world_from_depth(uv, depth);
    vec4 albedo = texel_at(gbuffer_albedo, p);
    vec4 normal = texel_at(gbuffer_normal, p);
    vec3 n = normalize(normal.xyz);
    vec3 l = frame.to_sun.xyz;
    vec3 v = normalize(frame.camera_position.xyz - world);
    float n_dot_l = max(dot(n, l), 0.0);
    float view_depth = dot(world - frame.camera_position.xyz, frame.camera_forward.xyz);
    float visibility = n_dot_l > 0.0 ? shadow_factor(world, n, view_depth) : 0.0;

    float roughness = clamp(normal.w, 0.02, 1.0);
    float metallic = albedo.a;
    vec3 diffuse = albedo.rgb * (1.0 - metallic) / PI;
    // Normalised Blinn-Phong; its strength fades to nothing for fully rough (Lambert) materials.
    float shininess = 2.0 / (roughness * roughness * roughness * roughness) - 2.0;
    vec3 h = normalize(l + v);
    vec3 f0 = mix(vec3(0.04), albedo.rgb, metallic);
    vec3 specular = f0 * (1.0 - roughness) * (shininess + 8.0) / (8.0 * PI) *
                    pow(max(dot(n, h), 0.0), max(shininess, 1.0));
    vec3 radiance = (diffuse + specular) * frame.sun_irradiance.rgb * n_dot_l * visibility;
#ifdef DIRECT_EMISSION
    radiance += texel_at(gbuffer_emission, p).rgb;
#endif
    imageStore(out_direct, p, vec4(radiance, 1.0));
}
