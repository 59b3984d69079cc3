// A texel of a 2D texture by its integer coordinate, for passes that read their inputs pixel by
// pixel. Include where a sampler2D is bound with a NEAREST-filtering sampler (mip level 0).
#ifndef COMMON_TEXEL_GLSL
#define COMMON_TEXEL_GLSL

// texel_at(t, px, size) is texelFetch(t, px, 0) of a texture of `size` texels: sampled at the
// texel's centre with explicit level 0, which nearest filtering maps back to exactly px (the
// centre lies half a texel from either edge, far beyond the coordinate's rounding). On
// llvmpipe a texelFetch takes a slower path than such a sample: the half-resolution resolve's
// two fetches per sample as samples gave 0.94x of lpv.resolve, direct.compose's two 0.87x,
// direct.shade's three 0.98x (atrium at 1024x600, medians of 8-12 interleaved rounds), the
// images bit-identical.
vec4 texel_at(sampler2D t, ivec2 px, vec2 size) {
    return textureLod(t, (vec2(px) + 0.5) / size, 0.0);
}

#endif
