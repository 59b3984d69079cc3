#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// The tiles iteration k of a gather works on (lpv/tiles.glsl): those whose sources hold light,
// and those whose next volume still holds light of iteration k - 2 (the same image), which must
// be cleared. The others would compute nothing: their accumulation stays, and their next volume
// is dark already (cleared before iteration 1, or left dark two iterations ago). The scatters'
// builds (LPV_SCATTER_TILES): the tiles whose own cells hold light (their sources; they clear
// the next volume every iteration).
//
// The compute propagators' builds append each tile's index to the list in any order and count
// it in the iteration's dispatch arguments. The graphics propagators' builds (LPV_DRAW_TILES)
// list the tiles in index order, with one workgroup that scans them 64 at a time, and count
// them in the instances of the iteration's indirect draw: the graphics scatter blends up to 6
// contributions into a cell in primitive order, and an order that changed from frame to frame
// (or between a build of every cascade and one of some) would change the sums' rounding.

layout(local_size_x = 64) in;
layout(binding = 1, std430) readonly buffer Lit {
    uint lit[];
};
layout(binding = 2, std430) buffer Dispatch {
    // per iteration: (LPV_TILE_ROW, rows, 1, list length), or for draws (vertices per tile,
    // list length, 0, 0), counted here
    uvec4 dispatch[];
};
layout(binding = 3, std430) writeonly buffer Tiles {
    uint tiles[];
};
layout(push_constant) uniform Push {
    uint iteration;
} push;

#define LPV_TILE_FLAGS
#include "lpv/tiles.glsl"

bool needed(uint i, uint k) {
    ivec3 tile = ivec3(lpv_tile_of_index(i));
#ifdef LPV_SCATTER_TILES
    return tile_lit(k, tile);
#else
    return sources_lit(k, tile) || (k >= 2u && tile_lit(k - 1u, tile));
#endif
}

#ifdef LPV_DRAW_TILES
shared uint scan[64];

void main() {
    uint k = push.iteration, lane = gl_LocalInvocationID.x, listed = 0u;
    for (uint start = 0u; start < lpv_tile_count(); start += 64u) {
        uint i = start + lane;
        uint flag = i < lpv_tile_count() && needed(i, k) ? 1u : 0u;
        // Inclusive prefix sum of the flags over the 64 lanes (Hillis-Steele).
        scan[lane] = flag;
        barrier();
        for (uint step = 1u; step < 64u; step *= 2u) {
            uint add = lane >= step ? scan[lane - step] : 0u;
            barrier();
            scan[lane] += add;
            barrier();
        }
        if (flag != 0u) tiles[listed + scan[lane] - 1u] = i;
        listed += scan[63];
        barrier();
    }
    if (lane == 0u) dispatch[k].y = listed;
}
#else
void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= lpv_tile_count()) return;
    uint k = push.iteration;
    if (needed(i, k)) {
        uint slot = atomicAdd(dispatch[k].w, 1u);
        tiles[slot] = i;
        atomicMax(dispatch[k].y, slot / LPV_TILE_ROW + 1u);
    }
}
#endif
