#version 460
// Arithmetic probe: 8 vec4 FMA chains per thread that feed each other (so nothing can be folded
// or hoisted), `iterations` times: 64 flops per thread and iteration. The result is written so
// the compiler keeps the work.
layout(local_size_x = 256) in;
layout(binding = 0, std430) buffer Data { vec4 data[]; };
layout(push_constant) uniform Push { uint iterations; } push;

void main() {
    uint i = gl_GlobalInvocationID.x;
    vec4 c = data[i] * 1e-3;
    vec4 x0 = c + 0.1, x1 = c + 0.2, x2 = c + 0.3, x3 = c + 0.4;
    vec4 x4 = c + 0.5, x5 = c + 0.6, x6 = c + 0.7, x7 = c + 0.8;
    for (uint k = 0u; k < push.iterations; ++k) {
        x0 = fma(x0, x1, c);
        x1 = fma(x1, x2, c);
        x2 = fma(x2, x3, c);
        x3 = fma(x3, x4, c);
        x4 = fma(x4, x5, c);
        x5 = fma(x5, x6, c);
        x6 = fma(x6, x7, c);
        x7 = fma(x7, x0, c);
    }
    data[i] = x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7;
}
