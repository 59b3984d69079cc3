#version 450
// What the frame contract asks of a G-buffer (engine/frame/gbuffer.hpp): albedo rgb (sRGB
// target), metallic in a; the unit world normal, roughness in w.
layout(location = 0) in vec3 v_normal;
layout(push_constant) uniform Draw {
    mat4 view_proj;
    vec4 color;
} draw;
layout(location = 0) out vec4 out_albedo;
layout(location = 1) out vec4 out_normal;

void main() {
    out_albedo = vec4(draw.color.rgb, 0.0);
    out_normal = vec4(normalize(v_normal), 1.0);
}
