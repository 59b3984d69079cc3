#version 460
#extension GL_GOOGLE_include_directive : require
#include "direct/frame.glsl"
// G-buffer: albedo (sRGB target, alpha = metallic) and world normal (w = roughness); with
// DIRECT_EMISSION (a scene with an emissive material) also the emitted radiance (the material's
// emissiveFactor times its emissive texture).

layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec2 v_uv;
layout(location = 0) out vec4 out_albedo;
layout(location = 1) out vec4 out_normal;
#ifdef DIRECT_EMISSION
layout(location = 2) out vec4 out_emission;
#endif

layout(binding = 1) uniform sampler2D base_color_texture;
#ifdef DIRECT_EMISSION
layout(binding = 2) uniform sampler2D emissive_texture;  // sRGB: linear colours; white: none
#endif
layout(push_constant) uniform Material {
    vec4 base_color;
    float roughness;
    float metallic;
    vec4 emissive;  // W/(m^2 sr) per channel
} material;

void main() {
    vec4 albedo = material.base_color * texture(base_color_texture, v_uv);
    vec3 n = normalize(v_normal);
    // Two-sided: thin geometry (curtains) seen from behind shades with the facing normal.
    if (!gl_FrontFacing) n = -n;
    out_albedo = vec4(albedo.rgb, material.metallic);
    out_normal = vec4(n, material.roughness);
#ifdef DIRECT_EMISSION
    out_emission = vec4(material.emissive.rgb * texture(emissive_texture, v_uv).rgb, 1.0);
#endif
}
