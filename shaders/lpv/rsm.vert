#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
// Reflective shadow maps of every cascade in one instanced draw: instance t renders tile t of
// one wide texture, clipped to it, in the light view of the cascade that tile serves
// (lpv::assign_rsm_tiles: cascades with identical views share one tile).

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec2 in_uv;
layout(location = 0) out vec3 v_normal;
layout(location = 1) out vec2 v_uv;
layout(location = 2) out flat int v_cascade;

layout(push_constant) uniform Draw {
    mat4 model;  // model to world (engine/frame/geometry.hpp)
    vec4 base_color;
    vec4 transmitted;
} draw;

out gl_PerVertex {
    vec4 gl_Position;
    float gl_ClipDistance[4];
};

void main() {
    int tile = gl_InstanceIndex, c = int(lpv.cascade[tile].rsm.z);
    vec4 clip = lpv.cascade[c].rsm_view_proj * (draw.model * vec4(in_position, 1.0));  // orthographic: w = 1
    gl_ClipDistance[0] = clip.x + 1.0;
    gl_ClipDistance[1] = 1.0 - clip.x;
    gl_ClipDistance[2] = clip.y + 1.0;
    gl_ClipDistance[3] = 1.0 - clip.y;
    clip.x = (clip.x + 1.0 + 2.0 * float(tile)) / float(lpv_rsm_tiles()) - 1.0;
    gl_Position = clip;
    v_normal = transpose(inverse(mat3(draw.model))) * in_normal;
    v_uv = in_uv;
    v_cascade = c;
}
