// The G-buffer as the resolve passes read it. Include after lpv/frame.glsl.
#ifndef LPV_GBUFFER_GLSL
#define LPV_GBUFFER_GLSL

// Whether a surface was drawn at a pixel of depth `depth` (standard or reversed-Z).
bool lpv_drawn(float depth) {
    bool reversed = (lpv.dims.w & LPV_FLAG_REVERSED_DEPTH) != 0u;
    return reversed ? depth > 0.0 : depth < 1.0;
}

// World position of G-buffer pixel px at depth `depth`.
vec3 lpv_world_position(ivec2 px, float depth) {
    vec2 uv = (vec2(px) + 0.5) / vec2(lpv.resolution.xy);
    vec4 w = lpv.camera_inv_view_proj * vec4(uv * 2.0 - 1.0, depth, 1.0);
    return w.xyz / w.w;
}

// A unit normal in 32 bits: octahedral, two 16-bit snorm halves (the half-resolution resolve's
// samples). Unpacked to within 1e-4 of unit length, not renormalised.
uint lpv_pack_normal(vec3 n) {
    n /= abs(n.x) + abs(n.y) + abs(n.z);
    vec2 o = n.z >= 0.0 ? n.xy : (1.0 - abs(n.yx)) * vec2(n.x >= 0.0 ? 1.0 : -1.0,
                                                           n.y >= 0.0 ? 1.0 : -1.0);
    return packSnorm2x16(o);
}
vec3 lpv_unpack_normal(uint packed) {
    vec2 o = unpackSnorm2x16(packed);
    vec3 n = vec3(o, 1.0 - abs(o.x) - abs(o.y));
    float t = max(-n.z, 0.0);
    n.xy += vec2(n.x >= 0.0 ? -t : t, n.y >= 0.0 ? -t : t);
    return n * inversesqrt(dot(n, n));
}

// One sample of the half-resolution resolve in one texel (RGBA32UI): its light (three f16: the
// resolve's irradiance / pi, the glossy walk's radiance), whether a surface was drawn there, its
// normal and its depth.
uvec4 lpv_pack_sample(vec3 light, bool drawn, vec3 n, float depth) {
    return uvec4(packHalf2x16(light.rg), packHalf2x16(vec2(light.b, drawn ? 1.0 : 0.0)),
                 drawn ? lpv_pack_normal(n) : 0u, floatBitsToUint(depth));
}

#endif
