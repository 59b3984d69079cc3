// One texel of a texture by its integer coordinate, for passes that read their inputs texel by
// texel. Only for a texture bound with a NEAREST-filtering sampler, and its mip level 0.
#ifndef COMMON_TEXEL_GLSL
#define COMMON_TEXEL_GLSL

// texel_at(t, p) is texelFetch(t, p, 0): a sample with explicit level 0 at the texel's centre,
// which nearest filtering maps back to exactly p (the centre lies half a texel from either
// edge, far beyond the coordinate's rounding), but on llvmpipe a texelFetch takes a slower path
// than such a sample. Atrium at 1024x600, interleaved A/B against the texelFetches:
// direct.compose (two per pixel) 0.87x, lpv.resolve 0.94-0.99x, direct.shade 0.98-0.99x, every
// image bit-identical.
vec4 texel_at(sampler2D t, ivec2 p) {
    return textureLod(t, (vec2(p) + 0.5) / vec2(textureSize(t, 0)), 0.0);
}
vec4 texel_at(sampler3D t, ivec3 p) {
    return textureLod(t, (vec3(p) + 0.5) / vec3(textureSize(t, 0)), 0.0);
}

#endif
