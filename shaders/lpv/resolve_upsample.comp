#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/gbuffer.glsl"
#include "common/texel.glsl"
#include "lpv/lpv_math.h"
#ifdef LPV_UPSAMPLE_GLOSSY
#include "lpv/glossy.glsl"
#endif
// The half-resolution resolve's second pass: the indirect light of every pixel from the
// irradiance / pi that resolve.comp (LPV_RESOLVE_HALF) computed at the top-left pixel of every
// 2x2 block.
// A pixel on such a sample takes it as it is; the others interpolate the 2 or 4 samples around
// them (bilinear), each weighted by how well it lies on the pixel's surface: its normal against
// the pixel's (cos^8) and its distance from the pixel's tangent plane, in units of two pixel
// footprints there (1 / (1 + x^2)^2), so that light does not cross a crease, an edge or a depth
// step. Written for llvmpipe, where every fetch and every operation counts: one texel per sample
// (lpv_pack_sample), read as a storage image (a texelFetch goes through llvmpipe's whole sampling
// path), the block's depths in one gather, its albedos and normals through texel_at, no pow or
// exp. Measured on the atrium at 1024x600, the resolve node (both passes) took 32.5 ms with
// texelFetch for the samples and the depths, 30.7 with the samples as storage and 30.0 with the
// depths' gather; then the albedos' 4 gathers of a channel each instead of 4 texelFetches gave
// 0.95x, the normals' 3 instead of 3 texelFetches 0.96x (6 interleaved runs each), and the same
// 7 texels through texel_at instead of the 7 gathers 0.95x (medians of 10 rounds, twice; the
// depths' gather as 3 texel_at: no better). The same texels, so the same image.
// Where no sample lies on the pixel's surface (thin geometry), the best of the four stands in,
// without the bilinear weights; where none was drawn at all, no indirect light. Then the
// albedo, at full resolution, as resolve.comp applies it.
//
// With LPV_UPSAMPLE_GLOSSY the same for the half-resolution glossy reflections (glossy.comp,
// LPV_GLOSSY_HALF), whose samples hold the light the lobe gathers and are "not drawn" where a
// surface has no lobe: each pixel's own reflectance (lpv_glossy_reflectance) times it is added
// to the indirect layer.

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D gbuffer_albedo;
layout(binding = 2) uniform sampler2D gbuffer_normal;
layout(binding = 3) uniform sampler2D gbuffer_depth;
layout(binding = 4, rgba32ui) uniform readonly uimage2D half_samples;  // lpv_pack_sample
#if defined(LPV_UPSAMPLE_GLOSSY)
layout(binding = 8, rgba16f) uniform image2D out_indirect;
#elif defined(LPV_UPSAMPLE_PACKED)
// The indirect layer as half floats in rows of 2 * (half width) pixels, two pixels per element,
// which the node copies into the image: on llvmpipe a store costs about the same for 16 bytes
// as for 8, and image stores are its slowest operation, so a block's 4 pixels go out in 2
// stores instead of 4. Atrium at 1024x600: 27.9 -> 25.2 ms for the resolve with 2 wide stores
// and no copy (6 interleaved runs); built, with its copy, 0.93x and 0.95x of the node against
// the stores per pixel (ab.sh, 10 rounds each, a slow block).
layout(binding = 8, std430) writeonly buffer Packed {
    uvec4 packed_pixels[];
};
#else
layout(binding = 8, rgba16f) uniform writeonly image2D out_indirect;
#endif

struct Sample {
    vec3 light;  // the resolve's irradiance / pi, or the glossy walk's radiance
    vec3 position;
    vec3 normal;
    float drawn;
};

Sample sample_at(ivec2 q, ivec2 size) {
    uvec4 packed = imageLoad(half_samples, q);
    vec2 b_drawn = unpackHalf2x16(packed.y);
    Sample s;
    s.light = vec3(unpackHalf2x16(packed.x), b_drawn.x);
    s.drawn = b_drawn.y;
    s.position = lpv_world_position(min(2 * q, size - 1), uintBitsToFloat(packed.w));
    s.normal = lpv_unpack_normal(packed.z);
    return s;
}

#ifdef LPV_UPSAMPLE_GLOSSY
// Pixel px (at p, normal n, G-buffer albedo `albedo`) gets the interpolated glossy light x
// through its reflectance, added.
void put(ivec2 px, int k, vec3 p, vec3 n, vec4 albedo, vec3 x) {
    vec3 glossy = lpv_glossy_reflectance(albedo, p, n, texel_at(gbuffer_normal, px).w) * x;
    imageStore(out_indirect, px, imageLoad(out_indirect, px) + vec4(glossy, 0.0));
}
#else
// The block's 4 pixels, k = 0..3 at (k & 1, k >> 1), written together at the end (write_block);
// a pixel that nothing reaches keeps its (0, 0, 0, 1).
vec4 block[4] = vec4[4](vec4(0.0, 0.0, 0.0, 1.0), vec4(0.0, 0.0, 0.0, 1.0),
                        vec4(0.0, 0.0, 0.0, 1.0), vec4(0.0, 0.0, 0.0, 1.0));
// Pixel k of the block (at p, normal n, G-buffer albedo `albedo`) gets the interpolated
// irradiance / pi x (resolve.comp) through the albedo.
void put(ivec2 px, int k, vec3 p, vec3 n, vec4 albedo, vec3 x) {
    block[k] = vec4(albedo.rgb * (1.0 - albedo.a) * x, 1.0);
}

void write_block(ivec2 q, ivec2 size, ivec2 half_size) {
#ifdef LPV_UPSAMPLE_PACKED
    uint row = uint(2 * half_size.x);  // pixels per row; the last column may be padding
    uint first = (uint(2 * q.y) * row + uint(2 * q.x)) / 2u;
    packed_pixels[first] = uvec4(packHalf2x16(block[0].xy), packHalf2x16(block[0].zw),
                                 packHalf2x16(block[1].xy), packHalf2x16(block[1].zw));
    packed_pixels[first + row / 2u] =
        uvec4(packHalf2x16(block[2].xy), packHalf2x16(block[2].zw), packHalf2x16(block[3].xy),
              packHalf2x16(block[3].zw));
#else
    for (int k = 0; k < 4; ++k) {
        ivec2 px = 2 * q + ivec2(k & 1, k >> 1);
        if (all(lessThan(px, size))) imageStore(out_indirect, px, block[k]);
    }
#endif
}
#endif

// One invocation per 2x2 block: its four pixels share the four samples around them (the block's
// own, its right, lower and diagonal neighbours'), decoded once.
void main() {
    ivec2 q = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = ivec2(lpv.resolution.xy);
    ivec2 half_size = (size + 1) / 2;
    if (any(greaterThanEqual(q, half_size))) return;
    Sample samples[4];
    for (int j = 0; j < 4; ++j) samples[j] = sample_at(min(q + ivec2(j & 1, j >> 1), half_size - 1), size);
    // The block's depths in one gather, (x, y, z, w) = pixels (0, 1), (1, 1), (1, 0), (0, 0) (the
    // sampler clamps a pixel past an odd size's edge to it), its albedos and the other three's
    // normals in that order, a texel each (texel_at: cheaper than a gather of a channel each).
    vec2 corner = vec2(2 * q + 1) / vec2(size);
    vec4 depths = textureGather(gbuffer_depth, corner);
    ivec2 last = size - 1;
    ivec2 lower = min(2 * q + ivec2(0, 1), last), diagonal = min(2 * q + 1, last),
          right = min(2 * q + ivec2(1, 0), last);
    mat4 albedos = mat4(texel_at(gbuffer_albedo, lower), texel_at(gbuffer_albedo, diagonal),
                        texel_at(gbuffer_albedo, right), texel_at(gbuffer_albedo, 2 * q));
    mat4x3 normals = mat4x3(texel_at(gbuffer_normal, lower).xyz,
                            texel_at(gbuffer_normal, diagonal).xyz,
                            texel_at(gbuffer_normal, right).xyz, vec3(0.0));  // w: unused
    // The block's own pixel is its sample (same depth, same position): its light as it is.
    if (samples[0].drawn > 0.0) {
        put(2 * q, 0, samples[0].position, samples[0].normal, albedos[3], samples[0].light);
    }
    for (int k = 1; k < 4; ++k) {
        ivec2 o = ivec2(k & 1, k >> 1);
        ivec2 px = 2 * q + o;
        if (any(greaterThanEqual(px, size))) continue;
        int gathered = k == 1 ? 2 : k == 2 ? 0 : 1;  // the pixel's lane in the gathers
        float depth = depths[gathered];
        if (lpv_drawn(depth)) {
            vec3 p = lpv_world_position(px, depth);
            vec3 n = normalize(normals[gathered]);
            // 1 / two pixel footprints at p.
            float inv_scale = 0.5 / (distance(p, lpv.camera_position.xyz) * lpv.params.z);
            vec2 t = vec2(o) * 0.5;  // 0 on the block's sample, 1/2 between two
            vec3 sum = vec3(0.0), best_sum = vec3(0.0);
            float weight = 0.0, best_weight = 0.0;
            for (int j = 0; j < 4; ++j) {
                Sample s = samples[j];
                float off_plane = dot(n, s.position - p) * inv_scale;
                float facing = max(dot(n, s.normal), 0.0);
                facing *= facing;
                facing *= facing;
                float near = 1.0 / (1.0 + off_plane * off_plane);
                float on_surface = s.drawn * facing * facing * near * near;
                vec2 b = mix(1.0 - t, t, vec2(j & 1, j >> 1));
                float w = b.x * b.y * on_surface;
                sum += w * s.light;
                weight += w;
                if (on_surface > best_weight) {
                    best_weight = on_surface;
                    best_sum = s.light;
                }
            }
            put(px, k, p, n, albedos[gathered], weight > 1e-3 ? sum / weight : best_sum);
        }
    }
#ifndef LPV_UPSAMPLE_GLOSSY
    write_block(q, size, half_size);
#endif
}
