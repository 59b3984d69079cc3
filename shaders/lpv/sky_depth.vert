#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/sky.glsl"
// The sky light's depth views (lpv/sky.glsl) in one instanced draw per mesh: instance
// t * directions + k renders row t's view (that of cascade sky_row_cascade(t)) along direction k
// into tile (k, t) of the atlas, clipped to its tile. Depth only.

layout(location = 0) in vec3 in_position;

layout(push_constant) uniform Push {
    mat4 model;  // model to world (engine/frame/geometry.hpp)
    vec4 unused;
    vec4 unused_transmitted;
} push;

out gl_PerVertex {
    vec4 gl_Position;
    float gl_ClipDistance[4];
};

void main() {
    int directions = int(sky.dims.x), rows = sky_rows();
    int t = gl_InstanceIndex / directions, k = gl_InstanceIndex % directions;
    vec3 p = sky_project(sky_row_cascade(t), k, (push.model * vec4(in_position, 1.0)).xyz);
    gl_ClipDistance[0] = p.x + 1.0;
    gl_ClipDistance[1] = 1.0 - p.x;
    gl_ClipDistance[2] = p.y + 1.0;
    gl_ClipDistance[3] = 1.0 - p.y;
    gl_Position = vec4((p.x + 1.0 + 2.0 * float(k)) / float(directions) - 1.0,
                       (p.y + 1.0 + 2.0 * float(t)) / float(rows) - 1.0, p.z, 1.0);
}
