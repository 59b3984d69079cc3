#version 460
// Bandwidth probe: dst = src. Each workgroup copies a contiguous block, 8 vec4 per thread, the
// threads of a step reading neighbouring vec4s (the pattern memory systems serve best).
layout(local_size_x = 256) in;
layout(binding = 0, std430) readonly buffer Src { vec4 src[]; };
layout(binding = 1, std430) writeonly buffer Dst { vec4 dst[]; };
layout(push_constant) uniform Push { uint count; } push;

void main() {
    uint base = gl_WorkGroupID.x * 256u * 8u + gl_LocalInvocationID.x;
    for (uint k = 0u; k < 8u; ++k) {
        uint i = base + k * 256u;
        if (i < push.count) dst[i] = src[i];
    }
}
