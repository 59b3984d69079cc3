#version 460
layout(location = 0) in flat int g_layer;
layout(location = 0) out vec4 out_color;
layout(push_constant) uniform Push { float base; } push;

// Slice s gets (s + 1) * base in red, its pixel coordinate in green/blue.
void main() { out_color = vec4(float(g_layer + 1) * push.base, gl_FragCoord.xy, 1.0); }
