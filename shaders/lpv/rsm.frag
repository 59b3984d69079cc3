#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
// RSM texel = a VPL: the flux it reflects, albedo * E * (texel area perpendicular to the light),
// so the total injected flux does not depend on the RSM resolution; and its world normal. With
// LPV_TRANSLUCENCY (Settings::translucency) also what a translucent sheet passes to its other
// side, its diffuse transmittance times the same irradiance and area (the injection's back VPL).

layout(location = 0) in vec3 v_normal;
layout(location = 1) in vec2 v_uv;
layout(location = 2) in flat int v_cascade;
layout(location = 0) out vec4 out_flux;
layout(location = 1) out vec4 out_normal;
#ifdef LPV_TRANSLUCENCY
// Settings::translucency: the flux a translucent sheet passes to its other side.
layout(location = 2) out vec4 out_transmitted;
#endif

layout(binding = 1) uniform sampler2D base_color_texture;
// The draw's model matrix (rsm.vert), its linear base colour.
layout(push_constant) uniform Draw {
    mat4 model;
    vec4 base_color;   // what it reflects diffusely (engine/frame/geometry.hpp)
    vec4 transmitted;  // rgb: what it passes
} material;

void main() {
    // What the sun sees first is lit on the side facing it: a surface whose normal points away
    // is the back of a thin sheet (a curtain), lit on its other side.
    vec3 to_sun = -lpv.sun_direction.xyz;
    vec3 n = normalize(v_normal);
    if (dot(n, to_sun) < 0.0) n = -n;
    vec3 albedo = (material.base_color * texture(base_color_texture, v_uv)).rgb;
    // Alpha 0: the VPL lies at the texel's centre (its offset in the injection's VPL images,
    // which these are at Settings::rsm_supersample 1; lpv/inject_point.glsl).
    out_flux = vec4(albedo * lpv.sun_irradiance.rgb * lpv.cascade[v_cascade].rsm.x, 0.0);
    out_normal = vec4(n, 0.0);
#ifdef LPV_TRANSLUCENCY
    out_transmitted = vec4(material.transmitted.rgb * lpv.sun_irradiance.rgb *
                               lpv.cascade[v_cascade].rsm.x,
                           1.0);
#endif
}
