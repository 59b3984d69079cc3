#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// The tiles iteration k of the compute gather works on (lpv/tiles.glsl): those whose sources
// hold light, and those whose next volume still holds light of iteration k - 2 (the same image),
// which must be cleared. The others would compute nothing: their accumulation stays, and their
// next volume is dark already (cleared before iteration 1, or left dark two iterations ago).
// The compute scatter's build (LPV_SCATTER_TILES): the tiles whose own cells hold light (its
// sources; it clears the next volume every iteration).
// Appends each tile's index to the list and counts it in the iteration's dispatch arguments.

layout(local_size_x = 64) in;
layout(binding = 1, std430) readonly buffer Lit {
    uint lit[];
};
layout(binding = 2, std430) buffer Dispatch {
    uvec4 dispatch[];  // per iteration: (LPV_TILE_ROW, rows, 1, list length), counted here
};
layout(binding = 3, std430) writeonly buffer Tiles {
    uint tiles[];
};
layout(push_constant) uniform Push {
    uint iteration;
} push;

#include "lpv/tiles.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= lpv_tile_count()) return;
    uint k = push.iteration;
    ivec3 tile = ivec3(lpv_tile_of_index(i));
#ifdef LPV_SCATTER_TILES
    bool needed = tile_lit(k, tile);
#else
    bool needed = sources_lit(k, tile) || (k >= 2u && tile_lit(k - 1u, tile));
#endif
    if (needed) {
        uint slot = atomicAdd(dispatch[k].w, 1u);
        tiles[slot] = i;
        atomicMax(dispatch[k].y, slot / LPV_TILE_ROW + 1u);
    }
}
