#version 460
#extension GL_GOOGLE_include_directive : require
#include "direct/frame.glsl"
// Direct sunlight: Blinn-Phong with cascaded shadow maps (PCF over hardware-filtered compares).
// Radiance units: a white Lambert surface facing the sun has radiance irradiance / pi.

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D gbuffer_albedo;
layout(binding = 2) uniform sampler2D gbuffer_normal;
layout(binding = 3) uniform sampler2D gbuffer_depth;
layout(binding = 4) uniform sampler2DArrayShadow shadow_map;
layout(binding = 5, rgba16f) uniform writeonly image2D out_direct;

const float PI = 3.14159265358979;

float shadow_factor(vec3 world, vec3 n, float view_depth) {
    int count = int(frame.shadow_params.x);
    int c = 0;
    while (c < count - 1 && view_depth > cascade_value(frame.cascade_far, c)) ++c;
    // Normal offset against acne, scaled by the cascade's texel size.
    float texel = cascade_value(frame.cascade_texel, c);
    vec3 p = world + n * texel * frame.shadow_params.z;
    vec4 clip = frame.cascade_view_proj[c] * vec4(p, 1.0);
    vec3 ndc = clip.xyz / clip.w;
    vec2 uv = ndc.xy * 0.5 + 0.5;
    if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || ndc.z > 1.0) return 1.0;
    float radius = frame.shadow_params.w;
    float step_uv = frame.shadow_params.y;
    float sum = 0.0;
    float weight = 0.0;
    for (float y = -radius; y <= radius; y += 1.0) {
        for (float x = -radius; x <= radius; x += 1.0) {
            sum += texture(shadow_map, vec4(uv + vec2(x, y) * step_uv, float(c), ndc.z));
            weight += 1.0;
        }
    }
    return sum / weight;
}

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, ivec2(frame.resolution.xy)))) return;
    float depth = texelFetch(gbuffer_depth, p, 0).r;
    if (depth >= 1.0) {
        imageStore(out_direct, p, vec4(0.0, 0.0, 0.0, 1.0));  // background: black sky
        return;
    }
    vec2 uv = (vec2(p) + 0.5) / vec2(frame.resolution.xy);
    vec3 world = world_from_depth(uv, depth);
    vec4 albedo = texelFetch(gbuffer_albedo, p, 0);
    vec4 normal = texelFetch(gbuffer_normal, p, 0);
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
    imageStore(out_direct, p, vec4(radiance, 1.0));
}
