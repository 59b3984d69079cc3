// Where the resolve reads the LPV's light for a surface point, shared by resolve.comp and the
// glossy reflections' read at a ray's hit (glossy.comp). Include after lpv/frame.glsl,
// common/texel.glsl and lpv/lpv_math.h.
#ifndef LPV_RESOLVE_READ_GLSL
#define LPV_RESOLVE_READ_GLSL

// The continuous cell coordinate of cascade c at which to sample the volumes for point p of unit
// normal n: the trilinear block in front of p with the cells beyond the geometry volume's
// blockers left out (resolve_block_coordinate; the block's three faces from one texel of `gv`
// and `gv_offset`, resolve_face_cell), every face open with occlusion off.
vec3 lpv_resolve_coordinate(int c, vec3 p, vec3 n, sampler3D gv, sampler3D gv_offset) {
    ResolveBlock block =
        resolve_block(p, n, lpv.cascade[c].origin_cell.xyz, lpv.cascade[c].origin_cell.w, lpv_n());
    ivec3 faces = lpv_texel(c, ivec3(resolve_face_cell(block)));
    bool occlusion = (lpv.dims.w & LPV_FLAG_OCCLUSION) != 0u;
    return resolve_block_coordinate(block, occlusion ? texel_at(gv, faces).xyz : vec3(0.0),
                                    texel_at(gv_offset, faces).xyz);
}

#endif
