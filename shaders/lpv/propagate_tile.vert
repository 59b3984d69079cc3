#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Graphics gather: one instance per listed tile of the iteration (propagate_tiles.comp's draw
// build, lpv/tiles.glsl), a quad of 4 strip vertices over the tile's 8x8 pixels of its layer;
// layer.geom routes it to that layer. The quad's edges lie on pixel edges, so it covers exactly
// the tile's pixel centres (clipped to its cascade's pixels).
layout(binding = 7, std430) readonly buffer Tiles {
    uint tiles[];  // this iteration's active tiles
};
#include "lpv/tiles.glsl"

layout(location = 0) out flat int v_layer;

void main() {
    uvec3 tile = lpv_tile_of_index(tiles[gl_InstanceIndex]);
    vec2 corner = vec2(gl_VertexIndex & 1, gl_VertexIndex >> 1);
    vec2 size = vec2(float(lpv_n() * lpv_cascades()), float(lpv_n()));
    // The tile's pixels, clipped to its cascade's (the next cascade's cells follow along X).
    ivec3 first = lpv_tile_first_texel(tile);
    int c = int(tile.x) / lpv_tiles_per_cascade();
    vec2 end = min(vec2(first.xy + ivec2(LPV_TILE_X, LPV_TILE_Y)),
                   vec2(float((c + 1) * lpv_n()), float(lpv_n())));
    vec2 pixel = mix(vec2(first.xy), end, corner);
    gl_Position = vec4(pixel / size * 2.0 - 1.0, 0.0, 1.0);
    v_layer = int(tile.z);
}
