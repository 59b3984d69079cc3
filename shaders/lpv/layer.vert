#version 460
// Layered full-screen pass: one full-screen triangle per instance; layer.geom sends instance i to
// layer i (the graphics gather propagation draws N instances, one per volume slice).
layout(location = 0) out flat int v_layer;

void main() {
    vec2 p = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
    v_layer = gl_InstanceIndex;
}
