#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// One propagation iteration, graphics scatter form: one instance per listed tile of the
// iteration (propagate_tiles.comp's scatter draw build: the tiles whose cells hold light,
// lpv/tiles.glsl), one point per cell of the tile (vertex i is cell (i mod 8, i / 8) of its 8x8x1
// tile; no vertex buffer). Fetches the cell's three SH vectors and its mask for
// propagate_scatter.geom; a cell past its cascade's edge (a partial tile) is dark.

layout(binding = 1, LPV_FORMAT) uniform readonly image3D src_r;
layout(binding = 2, LPV_FORMAT) uniform readonly image3D src_g;
layout(binding = 3, LPV_FORMAT) uniform readonly image3D src_b;
layout(binding = 4, LPV_FORMAT) uniform readonly image3D src_m;
layout(binding = 7, std430) readonly buffer Tiles {
    uint tiles[];  // this iteration's lit tiles
};
#include "lpv/tiles.glsl"

layout(location = 0) out flat ivec3 v_texel;
layout(location = 1) out flat vec4 v_r;
layout(location = 2) out flat vec4 v_g;
layout(location = 3) out flat vec4 v_b;
layout(location = 4) out flat vec4 v_m;

void main() {
    uvec3 tile = lpv_tile_of_index(tiles[gl_InstanceIndex]);
    int i = gl_VertexIndex;
    ivec3 t = lpv_tile_first_texel(tile) + ivec3(i % LPV_TILE_X, i / LPV_TILE_X, 0);
    int n = lpv_n();
    bool inside = lpv_tile_texel_inside(tile, t);
    ivec3 at = min(t, ivec3(n * lpv_cascades() - 1, n - 1, n - 1));
    v_texel = t;
    v_r = inside ? imageLoad(src_r, at) : vec4(0.0);
    v_g = inside ? imageLoad(src_g, at) : vec4(0.0);
    v_b = inside ? imageLoad(src_b, at) : vec4(0.0);
    v_m = inside ? imageLoad(src_m, at) : vec4(0.0);
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);  // placed by the geometry shader
}
