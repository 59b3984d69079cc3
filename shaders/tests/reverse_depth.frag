#version 460
// A standard depth buffer turned into reversed-Z (tests/lpv_gpu/host_contract_test.cpp): 1 - d.
layout(binding = 0) uniform sampler2D depth_in;

void main() {
    gl_FragDepth = 1.0 - texelFetch(depth_in, ivec2(gl_FragCoord.xy), 0).r;
}
