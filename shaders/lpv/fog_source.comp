#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
// What the fog's march reads (Settings::fog, fog.comp), one texel per cell: the LPV light's DC
// coefficients of R, G and B and the sun's visibility (sun_visibility.comp), copied from the four
// volumes that hold them, so that each step of the march makes one filtered fetch instead of
// four: on llvmpipe every trilinear fetch is a software gather of 8 texels. The copies are exact
// (the same format), so the march filters the same values.

layout(local_size_x = 4, local_size_y = 4, local_size_z = 4) in;
// Sampled, not storage: the kept volumes a reusing frame reads are sampled images.
layout(binding = 1) uniform sampler3D acc_r;
layout(binding = 2) uniform sampler3D acc_g;
layout(binding = 3) uniform sampler3D acc_b;
layout(binding = 4) uniform sampler3D sun_volume;
layout(binding = 5, LPV_FORMAT) uniform writeonly image3D source;

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= lpv_n() * lpv_cascades() || t.y >= lpv_n() || t.z >= lpv_n()) return;
    imageStore(source, t,
               vec4(texelFetch(acc_r, t, 0).x, texelFetch(acc_g, t, 0).x, texelFetch(acc_b, t, 0).x,
                    texelFetch(sun_volume, t, 0).x));
}
