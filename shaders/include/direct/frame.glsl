// Per-frame constants of the direct-lighting nodes (std140). Mirrors direct::FrameUniforms in
// modules/direct/include/direct/frame_uniforms.hpp: change both together.
#ifndef DIRECT_FRAME_GLSL
#define DIRECT_FRAME_GLSL

#ifndef FRAME_BINDING
#define FRAME_BINDING 0
#endif

#define MAX_CASCADES 8

layout(std140, binding = FRAME_BINDING) uniform Frame {
    mat4 view_proj;
    mat4 inv_view_proj;
    vec4 camera_position;        // xyz
    vec4 camera_forward;         // xyz, unit
    vec4 to_sun;                 // xyz: unit direction towards the sun
    vec4 sun_irradiance;         // rgb: colour * irradiance, W/m^2 on a plane facing the sun
    vec4 shadow_params;          // x: cascades, y: 1 / shadow resolution, z: normal offset (texels), w: PCF radius (texels)
    vec4 cascade_far[2];         // view depth at which cascade i ends
    vec4 cascade_texel[2];       // world size of one shadow texel in cascade i
    mat4 cascade_view_proj[MAX_CASCADES];
    uvec4 resolution;            // xy: render size
    vec4 tonemap;                // x: exposure, y: operator (0 clamp, 1 Reinhard, 2 ACES), z: encode sRGB
} frame;

float cascade_value(vec4 packed[2], int i) { return packed[i >> 2][i & 3]; }

vec3 world_from_depth(vec2 uv, float depth) {
    vec4 clip = vec4(uv * 2.0 - 1.0, depth, 1.0);
    vec4 world = frame.inv_view_proj * clip;
    return world.xyz / world.w;
}

#endif
