#version 450
// The host sample's own G-buffer pass (not the engine's): world-space meshes, one colour each.
layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;
layout(push_constant) uniform Draw {
    mat4 view_proj;
    vec4 color;
} draw;
layout(location = 0) out vec3 v_normal;

void main() {
    gl_Position = draw.view_proj * vec4(in_position, 1.0);
    v_normal = in_normal;
}
