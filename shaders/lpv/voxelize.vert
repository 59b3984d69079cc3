#version 460
#extension GL_GOOGLE_include_directive : require
#include "lpv/frame.glsl"
// The geometry volume's voxelization (lpv.voxelize): the scene drawn once per voxelization tile
// and axis, instanced (instance 3 t + a: tile t seen along axis a), each instance
// orthographically onto its tile of a wide target, clipped to its tile: the tile's grid
// (lpv_voxel_grid: a cascade's cube, or one that the cascades holding the whole scene share)
// along axis a, its depth the grid's extent along a. A fragment is a sample of the scene's
// surfaces projected onto the faces of that axis (voxelize.frag).

layout(location = 0) in vec3 in_position;
layout(location = 0) out vec3 v_position;
layout(location = 1) out flat int v_instance;

layout(push_constant) uniform Push {
    mat4 model;  // model to world (engine/frame/geometry.hpp)
    vec4 fragment_coverage;  // voxelize.frag
    vec4 unused;             // the diffuse transmittance (ModuleGeometryPass)
} push;

out gl_PerVertex {
    vec4 gl_Position;
    float gl_ClipDistance[4];
};

void main() {
    int t = gl_InstanceIndex / 3, a = gl_InstanceIndex % 3;
    vec4 grid = lpv_voxel_grid(t);
    float extent = float(LPV_VOXEL_SAMPLES * lpv_n()) * grid.w;
    vec3 world = (push.model * vec4(in_position, 1.0)).xyz;
    vec3 l = (world - grid.xyz) / extent;  // the grid: [0, 1]^3
    vec2 uv = vec2(l[(a + 1) % 3], l[(a + 2) % 3]) * 2.0 - 1.0;
    gl_ClipDistance[0] = uv.x + 1.0;
    gl_ClipDistance[1] = 1.0 - uv.x;
    gl_ClipDistance[2] = uv.y + 1.0;
    gl_ClipDistance[3] = 1.0 - uv.y;
    float tiles = float(3 * lpv_voxel_tiles());
    gl_Position = vec4((uv.x + 1.0 + 2.0 * float(gl_InstanceIndex)) / tiles - 1.0, uv.y, l[a], 1.0);
    v_position = world;
    v_instance = gl_InstanceIndex;
}
