#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_atomic_float : enable
#include "lpv/frame.glsl"
#include "lpv/lpv_math.h"
// Voxelization: a fragment of the scene projected along axis a covers one pixel of its tile's
// grid (lpv_voxel_grid), (pixel / s)^2 of the face of a cell of size s, on the face of axis a
// between the cell centres around its position (lpv_math.h, face_texel). Whatever the surface's
// orientation, that is its area projected onto the face: summed over fragments, the face's
// coverage. It adds to every cascade that reads the tile (the cascades holding the whole scene
// share one, at the finest of their cells: the coarser ones get 4, 16, 64 samples per face
// where their own grid gives 4). Atomic adds into LPV_GV_FLOATS floats per cell (float atomics,
// or fixed point with INTEGER_ATOMICS); voxelize_pack.comp turns the sums into the geometry
// volume.

layout(location = 0) in vec3 v_position;
layout(location = 1) in flat int v_instance;
layout(location = 0) out vec4 unused;  // the target only sets the render area

#ifdef INTEGER_ATOMICS
layout(binding = 1, std430) buffer Coverage { int coverage[]; };
#else
layout(binding = 1, std430) buffer Coverage { float coverage[]; };
#endif
layout(push_constant) uniform Push {
    mat4 model;               // voxelize.vert
    vec4 fragment_coverage;  // x: unused, yzw: the draw's diffuse albedo
    vec4 unused;             // the diffuse transmittance (ModuleGeometryPass)
} push;

void add(int at, float value) {
#ifdef INTEGER_ATOMICS
    atomicAdd(coverage[at], int(round(value * LPV_COVERAGE_SCALE)));
#else
    atomicAdd(coverage[at], value);
#endif
}

void main() {
    unused = vec4(0.0);
    int tile = v_instance / 3, a = v_instance % 3;
    float pixel = lpv_voxel_grid(tile).w;
    for (int c = 0; c < lpv_cascades(); ++c) {
        if (lpv.cascade[c].voxel.x != tile) continue;
        float cell = lpv.cascade[c].origin_cell.w;
        vec3 u = (v_position - lpv.cascade[c].origin_cell.xyz) / cell;
        ivec3 t = face_texel(u, a);
        if (!lpv_inside(t)) continue;
        float coverage = (pixel / cell) * (pixel / cell);
        int at = lpv_index(c, t) * LPV_GV_FLOATS;
        add(at + a, coverage);
        add(at + 4 + a, coverage * face_offset(u, a));
#ifdef LPV_ALBEDO
        // Settings::bounces: the albedo of what covers the cell's faces, weighted by coverage.
        for (int k = 0; k < 3; ++k) add(at + 8 + k, coverage * push.fragment_coverage[k + 1]);
        add(at + 11, coverage);
#endif
    }
}
