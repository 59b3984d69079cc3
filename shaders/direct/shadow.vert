#version 460
// Depth-only rendering into one shadow cascade.
layout(location = 0) in vec3 in_position;
layout(push_constant) uniform Push { mat4 view_proj; } push;

void main() { gl_Position = push.view_proj * vec4(in_position, 1.0); }
