// One texel of a texture by its integer coordinate, for passes that read their inputs texel by
// texel. Only for a texture bound with a NEAREST-filtering sampler, and its mip level 0.
#ifndef COMMON_TEXEL_GLSL
#define COMMON_TEXEL_GLSL

// texel_at(t, p) is texelFetch(t, p, 0): a sample with explicit level 0 at the texel's centre,
// which nearest filtering maps back to exactly p (the centre lies half a texel from either
// edge, far beyond the coordinate's rounding), but on llvmpipe a texelFetch takes a slower path
// than such a sample. Atrium at 1024x600, interleaved A/B against the texelFetches (ab.sh),
// every image bit-identical: direct.compose (two per pixel) 0.87-0.89x, lpv.inject.compute
// 0.91-0.98x, lpv.resolve 0.96-0.99x, direct.shade 0.98x; in 3D lpv.bounce2 0.82x and
// lpv.fog.source 0.89x; and in the resolve's upsampling 7 of them instead of 7 gathers of a
// channel each, 0.95x. A storage image's imageLoad is cheaper still where a pass can have one:
// the gather's sources read this way took 1.2x their imageLoads' time, the upsampling's packed
// samples 1.05x.

// With the texture's size given: for a loop that reads one texture many times (the query is
// not hoisted out of it).
vec4 texel_at(sampler2D t, ivec2 p, vec2 size) {
    return textureLod(t, (vec2(p) + 0.5) / size, 0.0);
}
vec4 texel_at(sampler2D t, ivec2 p) { return texel_at(t, p, vec2(textureSize(t, 0))); }
vec4 texel_at(sampler3D t, ivec3 p) {
    return textureLod(t, (vec3(p) + 0.5) / vec3(textureSize(t, 0)), 0.0);
}

#endif
