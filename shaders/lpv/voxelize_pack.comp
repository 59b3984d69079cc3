#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
// Voxelization, end: the summed coverage of every cell's three lower faces (voxelize.frag) into
// the geometry volume, at most 1 (two surfaces in one slab, a thin wall's two sides, cover a face
// once), and the mean position of what covers each into the offsets' volume.
layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
#ifdef INTEGER_ATOMICS
layout(binding = 1, std430) readonly buffer Coverage { int coverage[]; };
#else
layout(binding = 1, std430) readonly buffer Coverage { float coverage[]; };
#endif
layout(binding = 2, LPV_FORMAT) uniform writeonly image3D gv;
// Where each face's blockers lie: their coverage-weighted mean position from the face, in cells.
layout(binding = 4, LPV_FORMAT) uniform writeonly image3D gv_offset;
#ifdef LPV_ALBEDO
// Settings::bounces: the mean albedo of what covers the cell's faces (rgb; 0 where nothing does).
layout(binding = 3, LPV_FORMAT) uniform writeonly image3D albedo;
#endif

float sum(int at) {
#ifdef INTEGER_ATOMICS
    return float(coverage[at]) / LPV_COVERAGE_SCALE;
#else
    return coverage[at];
#endif
}

void main() {
    ivec3 t = ivec3(gl_GlobalInvocationID);
    if (t.x >= lpv_n() * lpv_cascades() || t.y >= lpv_n() || t.z >= lpv_n()) return;
    int i = lpv_index(lpv_cascade_of(t), lpv_cell_of(t)) * LPV_GV_FLOATS;
    vec3 coverage = vec3(sum(i), sum(i + 1), sum(i + 2));
    imageStore(gv, t, vec4(min(vec3(1.0), coverage), 0.0));
    vec3 at = vec3(sum(i + 4), sum(i + 5), sum(i + 6));
    bvec3 covered = greaterThan(coverage, vec3(0.0));
    imageStore(gv_offset, t, vec4(mix(vec3(0.0), at / max(coverage, vec3(1e-30)), covered), 0.0));
#ifdef LPV_ALBEDO
    float weight = sum(i + 11);
    vec3 mean = weight > 0.0 ? vec3(sum(i + 8), sum(i + 9), sum(i + 10)) / weight : vec3(0.0);
    imageStore(albedo, t, vec4(mean, 0.0));
#endif
}
