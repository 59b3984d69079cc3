#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// The propagators' tile flags of layer 0 (lpv/tiles.glsl): whether some cell of the tile holds
// injected light, so that the first iteration's list leaves out the tiles that neither hold nor
// neighbour any (before, layer 0 flagged every tile: the first iteration ran over the whole
// volume). One invocation per tile writes its flag, lit or not.

layout(local_size_x = 64) in;
layout(binding = 1, LPV_FORMAT) uniform readonly image3D injected_r;
layout(binding = 2, LPV_FORMAT) uniform readonly image3D injected_g;
layout(binding = 3, LPV_FORMAT) uniform readonly image3D injected_b;
layout(binding = 4, std430) writeonly buffer Lit {
    uint lit[];
};

#include "lpv/tiles.glsl"

bool is_lit(vec4 c) { return any(notEqual(c, vec4(0.0))); }

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= lpv_tile_count()) return;
    uvec3 tile = lpv_tile_of_index(i);
    ivec3 base = lpv_tile_first_texel(tile);
    // A partial tile at its cascade's edge reads its last cells again instead of past the edge.
    int c = int(tile.x) / lpv_tiles_per_cascade(), n = lpv_n();
    ivec3 last = ivec3(min(base.x + LPV_TILE_X - 1, (c + 1) * n - 1),
                       min(base.y + LPV_TILE_Y - 1, n - 1), base.z);
    bool lit_tile = false;
    for (int y = 0; y < LPV_TILE_Y; ++y) {
        for (int x = 0; x < LPV_TILE_X; ++x) {
            ivec3 t = min(base + ivec3(x, y, 0), last);
            lit_tile = lit_tile || is_lit(imageLoad(injected_r, t)) ||
                       is_lit(imageLoad(injected_g, t)) || is_lit(imageLoad(injected_b, t));
        }
    }
    lit[lit_slot(0u, lpv_tile_of_index(i))] = lit_tile ? 1u : 0u;
}
