#version 460
// Graphics injection: one point per RSM texel, no vertex buffer; the geometry shader
// (inject_rsm.geom) reads its texel and places the VPL's point.
layout(location = 0) out flat int v_index;

void main() {
    v_index = gl_VertexIndex;
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);  // placed by the geometry shader
}
