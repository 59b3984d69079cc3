#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
#include "common/texel.glsl"
// lpv.rsm.vpls (Settings::rsm_supersample k > 1): the VPLs of every block of k x k rendered RSM
// texels, merged by the cell they go into. One thread per block. Each rendered texel is a VPL
// (rsm.frag: flux = albedo x irradiance x its area) that the injection would put into the cell
// containing p + s/2 n; the texels bound for the same cell become one VPL of
//  - their summed flux (and, LPV_TRANSLUCENCY, transmitted flux: its far-side VPL goes half a
//    cell behind the merged one, where a texel's might go into another cell than its group's),
//  - their luminance-weighted mean normal N (|N| <= 1: the injection uses it as it is, for a
//    lobe sh_cos(N) F / pi and a mask (N L, L) that are the sums of the texels' own, exactly for
//    the luminance and the mask, and for every channel where the texels share a colour),
//  - at the point P = q - s/2 N, q the texels' luminance-weighted mean of p + s/2 n (inside their
//    cell, which is convex; lpv_math.h, merged_vpl_position), so that the injection's P + s/2 N
//    puts it into that cell.
// Each texel's flux is first weighed by rsm_grazing_weight and the block's rescaled to its
// rendered sum per channel (lpv_math.h): a face the sun grazes gives its texels' light to the
// block's other texels. So the injection receives what it would from every rendered texel, cell
// by cell, at the VPLs' count, less the grazing faces' coin tosses. A block gives up to `slots`
// VPLs (lpv::rsm_vpl_slots; the rows of slot m follow those of slot m - 1: the images are
// (rsm x cascades) x (rsm x slots)), its cells in increasing order of vpl_cell_key
// (lpv_math.h); where it has more cells, the last slot takes the remaining cells' texels too
// (their flux stays, in that slot's cell). The CPU reference is
// lpv::merge_rsm_block.
// P goes to the injection as its depth in the light's view and its offset from the block's
// centre in VPL texels, U in the flux's alpha and V in the normal's (the rendered RSM's texels
// carry offset 0: rsm.frag). A slot with nothing has depth 1 and zero flux.

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 1) uniform sampler2D rsm_flux;
layout(binding = 2) uniform sampler2D rsm_normal;
layout(binding = 3) uniform sampler2D rsm_depth;
layout(binding = 4, rgba32f) uniform writeonly image2D vpl_flux;
layout(binding = 5, rgba32f) uniform writeonly image2D vpl_normal;
layout(binding = 6, r32f) uniform writeonly image2D vpl_depth;
#ifdef LPV_TRANSLUCENCY
layout(binding = 7) uniform sampler2D rsm_transmitted;
layout(binding = 8, rgba32f) uniform writeonly image2D vpl_transmitted;
#endif

const int NONE = 0x7fffffff;

void main() {
    int rsm = int(lpv.dims.z);
    ivec2 block = ivec2(gl_GlobalInvocationID.xy);
    if (block.x >= rsm * lpv_cascades() || block.y >= rsm) return;
    vec2 size = vec2(textureSize(rsm_depth, 0));
    int k = int(size.y) / rsm;
    int c = block.x / rsm;
    int tile = rsm * k;  // rendered texels per tile side
    // The rendered tile's first column: the cascade's view's, which it may share with another
    // cascade (lpv::assign_rsm_tiles); the block's own column in it.
    int tile_x = lpv_rsm_tile(c) * tile;
    mat4 inv = lpv.cascade[c].rsm_inv_view_proj;
    vec3 origin = lpv.cascade[c].origin_cell.xyz;
    float s = lpv.cascade[c].origin_cell.w;
    int n = lpv_n();
    ivec2 first = ivec2(tile_x + (block.x - c * rsm) * k, block.y * k);
    int slots = imageSize(vpl_depth).y / rsm;  // lpv::rsm_vpl_slots

    // The block's cells in increasing key order (vpl_cell_key), one scan of its texels per
    // cell, so that nothing is kept per cell: the first scan finds the smallest key, each next
    // one sums the lit texels of the current key (at the last slot, of it and every key after
    // it) and finds the next key. A cell whose texels carry nothing takes no slot.
    // The same scan sums the block's flux, as rendered and weighed by rsm_grazing_weight, for
    // the rescale that keeps the block's flux where its grazing texels give theirs up.
    vec3 to_sun = -lpv.sun_direction.xyz;
    vec3 total = vec3(0.0), weighted = vec3(0.0), total_tr = vec3(0.0), weighted_tr = vec3(0.0);
    int current = NONE;
    for (int j = 0; j < k; ++j) {
        for (int i = 0; i < k; ++i) {
            ivec2 h = first + ivec2(i, j);
            float d = texel_at(rsm_depth, h, size).r;
            if (d >= 1.0) continue;
            vec2 uv = (vec2(h.x - tile_x, h.y) + 0.5) / float(tile);
            vec4 p = inv * vec4(uv * 2.0 - 1.0, d, 1.0);
            vec3 nh = texel_at(rsm_normal, h, size).xyz;
            vec3 q = vpl_target(p.xyz / p.w, nh, s);
            current = min(current, vpl_cell_key(q, origin, s, n));
            float g = rsm_grazing_weight(nh, to_sun);
            vec3 f = texel_at(rsm_flux, h, size).rgb;
            total += f;
            weighted += g * f;
#ifdef LPV_TRANSLUCENCY
            vec3 tr = texel_at(rsm_transmitted, h, size).rgb;
            total_tr += tr;
            weighted_tr += g * tr;
#endif
        }
    }
    vec3 rescale = rsm_grazing_rescale(total, weighted);
    vec3 rescale_tr = rsm_grazing_rescale(total_tr, weighted_tr);
    int m = 0;
    while (current != NONE && m < slots) {
        bool last = m == slots - 1;
        int next = NONE;
        vec3 flux = vec3(0.0), transmitted = vec3(0.0), normal = vec3(0.0), target = vec3(0.0);
        float weight = 0.0;
        for (int j = 0; j < k; ++j) {
            for (int i = 0; i < k; ++i) {
                ivec2 h = first + ivec2(i, j);
                float d = texel_at(rsm_depth, h, size).r;
                if (d >= 1.0) continue;
                vec2 uv = (vec2(h.x - tile_x, h.y) + 0.5) / float(tile);
                vec4 p = inv * vec4(uv * 2.0 - 1.0, d, 1.0);
                vec3 nh = texel_at(rsm_normal, h, size).xyz;
                vec3 q = vpl_target(p.xyz / p.w, nh, s);
                int key = vpl_cell_key(q, origin, s, n);
                if (key == current || (last && key > current)) {
                    float g = rsm_grazing_weight(nh, to_sun);
                    vec3 f = g * rescale * texel_at(rsm_flux, h, size).rgb;
                    vec3 tr = vec3(0.0);
#ifdef LPV_TRANSLUCENCY
                    tr = g * rescale_tr * texel_at(rsm_transmitted, h, size).rgb;
#endif
                    float w = luminance_of(f + tr);
                    if (!(w > 0.0)) continue;
                    flux += f;
                    transmitted += tr;
                    normal += w * nh;
                    target += w * q;
                    weight += w;
                } else if (key > current) {
                    next = min(next, key);
                }
            }
        }
        if (weight > 0.0) {
            vec3 nm = normal / weight;
            vec3 pm = merged_vpl_position(target / weight, nm,
                                          vpl_key_corner(current, origin, s, n), s);
            vec4 clip = lpv.cascade[c].rsm_view_proj * vec4(pm, 1.0);
            vec2 offset =
                (clip.xy * 0.5 + 0.5) * float(rsm) - (vec2(block.x - c * rsm, block.y) + 0.5);
            ivec2 t = ivec2(block.x, block.y + m * rsm);
            imageStore(vpl_flux, t, vec4(flux, offset.x));
            imageStore(vpl_normal, t, vec4(nm, offset.y));
            imageStore(vpl_depth, t, vec4(min(clip.z, 0.99999994)));  // below 1: "nothing"
#ifdef LPV_TRANSLUCENCY
            imageStore(vpl_transmitted, t, vec4(transmitted, 0.0));
#endif
            ++m;
        }
        current = last ? NONE : next;
    }
    for (; m < slots; ++m) {
        ivec2 t = ivec2(block.x, block.y + m * rsm);
        imageStore(vpl_flux, t, vec4(0.0));
        imageStore(vpl_normal, t, vec4(0.0));
        imageStore(vpl_depth, t, vec4(1.0));
#ifdef LPV_TRANSLUCENCY
        imageStore(vpl_transmitted, t, vec4(0.0));
#endif
    }
}
