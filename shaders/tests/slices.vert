#version 460
// Layered rendering: one full-screen triangle per instance; the geometry shader sends instance i
// to layer i.
layout(location = 0) out flat int v_layer;

void main() {
    vec2 p = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
    v_layer = gl_InstanceIndex;
}
