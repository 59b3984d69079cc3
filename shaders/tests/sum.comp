#version 460
// Test kernel: dst[i] = src_image(i % w, i / w) + buffer[i] (reads an image the previous node
// wrote and a storage buffer), for the compute -> compute chain test.
layout(local_size_x = 64) in;
layout(binding = 0) uniform sampler2D src;
layout(binding = 1, std430) readonly buffer Add { float add[]; };
layout(binding = 2, std430) writeonly buffer Dst { float dst[]; };
layout(push_constant) uniform Push { uint width; uint count; } push;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= push.count) return;
    ivec2 p = ivec2(i % push.width, i / push.width);
    dst[i] = texelFetch(src, p, 0).r + add[i];
}
