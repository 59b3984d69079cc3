// The propagators' active tiles (propagate_tiles.comp, tiles_seed.comp; propagate_gather.comp
// and .frag, propagate_scatter.comp and .frag, propagate_tile.vert, propagate_scatter.vert).
// Include after lpv/frame.glsl and lpv/lpv_math.h; where LPV_TILE_FLAGS is defined (the tile
// pass) with the flags bound as
//     buffer ... { uint lit[]; };
// and where LPV_TILE_LIST is defined (the compute propagators) with the iteration's list as
//     buffer ... { uint tiles[]; };
//
// A tile is 8x8x1 cells of the whole volume (a compute propagator's workgroup, a graphics
// propagator's instance), indexed x-fastest over lpv_tile_grid(). Flag layer L says whether some
// cell of the tile sent light out of iteration L - 1 (layer 0: whether some cell holds injected
// light, tiles_seed.comp). Iteration k reads layer k and writes layer k + 1.
//
// Why a list, not a test in the gather: llvmpipe runs the body of every `if`, masked, even when
// no lane takes it, so a tile that found its sources dark and returned still paid for the gather's
// arithmetic. Tiles that need no work are left out of the iteration's dispatch instead.
#ifndef LPV_TILES_GLSL
#define LPV_TILES_GLSL

#define LPV_TILE_X 8
#define LPV_TILE_Y 8
// An iteration's list is dispatched as rows of this many workgroups (VkDispatchIndirectCommand
// (LPV_TILE_ROW, rows, 1), its 4th word the list's length): a volume can have more tiles than a
// dispatch's x may count (65535), and a row of 8 wastes at most 7 workgroups.
#define LPV_TILE_ROW 8u

// Each cascade has its own columns of tiles, (N + 7) / 8 of them, and its tiles start at the
// cell of its propagation box's first one (lpv::propagation_box) mod 8, rounded down to a
// multiple of 4, so that the box fills its tiles: the atrium's boxes take 12672 lanes' tiles
// where a grid from cell 0 took 16896 for the same cells. (Rounded to 4: the graphics gather's
// quads cover a tile's pixels, and llvmpipe shades in blocks of 4 x 4 pixels: quads at any
// cell took 1.1x the graphics gather's time.) The cells before that corner lie outside the box,
// where nothing propagates, and no tile covers them; a tile's cells past the cascade's edge are
// not its (lpv_tile_texel_inside).
int lpv_tiles_per_cascade() { return (lpv_n() + LPV_TILE_X - 1) / LPV_TILE_X; }
ivec2 lpv_tile_shift(int c) { return (lpv.cascade[c].box_min.xy % ivec2(LPV_TILE_X, LPV_TILE_Y)) / 4 * 4; }
uvec3 lpv_tile_grid() {
    uint n = uint(lpv_n());
    return uvec3(uint(lpv_tiles_per_cascade() * lpv_cascades()), (n + LPV_TILE_Y - 1) / LPV_TILE_Y,
                 n);
}
uint lpv_tile_count() {
    uvec3 g = lpv_tile_grid();
    return g.x * g.y * g.z;
}
uint lpv_tile_index(uvec3 tile) {
    uvec3 g = lpv_tile_grid();
    return (tile.z * g.y + tile.y) * g.x + tile.x;
}
uvec3 lpv_tile_of_index(uint i) {
    uvec3 g = lpv_tile_grid();
    return uvec3(i % g.x, (i / g.x) % g.y, i / (g.x * g.y));
}

// The first texel (of the whole volume) of tile `tile`.
ivec3 lpv_tile_first_texel(uvec3 tile) {
    int per = lpv_tiles_per_cascade(), c = int(tile.x) / per;
    ivec2 shift = lpv_tile_shift(c);
    return ivec3(c * lpv_n() + shift.x + (int(tile.x) - c * per) * LPV_TILE_X,
                 shift.y + int(tile.y) * LPV_TILE_Y, int(tile.z));
}
// Whether texel t, of tile `tile`, is a cell of the tile's cascade (not past its edge).
bool lpv_tile_texel_inside(uvec3 tile, ivec3 t) {
    int c = int(tile.x) / lpv_tiles_per_cascade(), n = lpv_n();
    return t.x < (c + 1) * n && t.y < n && t.z < n;
}
// The tile that holds texel t of the whole volume (a cell of its cascade's propagation box).
uvec3 lpv_tile_of_texel(ivec3 t) {
    int n = lpv_n(), c = t.x / n;
    ivec2 shift = lpv_tile_shift(c);
    ivec2 local = max(ivec2(t.x - c * n, t.y) - shift, ivec2(0));
    return uvec3(uint(c * lpv_tiles_per_cascade() + local.x / LPV_TILE_X),
                 uint(local.y / LPV_TILE_Y), uint(t.z));
}

// Where tile `tile`'s flag of layer `layer` is.
uint lit_slot(uint layer, uvec3 tile) { return layer * lpv_tile_count() + lpv_tile_index(tile); }

#ifdef LPV_TILE_LIST
// The tile this workgroup of an iteration's dispatch works on, and the texel of this invocation
// in it; false for the last row's spare workgroups, past the list's end (`count`, its length),
// and for the invocations past the edge of the tile's cascade.
bool lpv_listed_texel(uint count, out uvec3 tile, out ivec3 texel) {
    uint slot = gl_WorkGroupID.y * LPV_TILE_ROW + gl_WorkGroupID.x;
    tile = lpv_tile_of_index(slot < count ? tiles[slot] : 0u);
    texel = lpv_tile_first_texel(tile) + ivec3(gl_LocalInvocationID);
    return slot < count && lpv_tile_texel_inside(tile, texel);
}

#endif

#ifdef LPV_TILE_FLAGS
// Whether the tile (outside the volume: never) has light in layer `layer`.
bool tile_lit(uint layer, ivec3 tile) {
    if (any(lessThan(tile, ivec3(0))) || any(greaterThanEqual(tile, ivec3(lpv_tile_grid()))))
        return false;
    return lit[lit_slot(layer, uvec3(tile))] != 0u;
}

// Whether the sources of some cell of the tile hold light in layer `layer`: the cells' 6
// neighbours lie in the tile itself and its 6 face neighbours.
bool sources_lit(uint layer, ivec3 tile) {
    bool any_lit = tile_lit(layer, tile);
    for (int i = 0; i < LPV_NEIGHBOUR_COUNT; ++i)
        any_lit = any_lit || tile_lit(layer, tile + neighbour_offset(i));
    return any_lit;
}

#endif

#endif
