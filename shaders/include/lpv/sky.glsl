// The sky light's constants (std140) and its views: mirrors lpv::SkyUniforms in
// modules/lpv/include/lpv/uniforms.hpp; change both together.
//
// The sky is seen from every cell along LPV_SKY_DIRECTIONS directions d_k towards it (equal
// solid angles over the upper hemisphere). For each view and direction, lpv.sky renders the
// scene's depth orthographically along -d_k into tile (k, t) of one atlas, row t the view's: a
// cascade's bounding sphere (centre, radius r), or the scene's for the cascades that hold the
// whole scene, which share that row (lpv::sky_uniforms, assign_sky_tiles), seen from the sky,
// its depth 0 at `reach` towards the sky (as far as the scene goes) and 1 at r away from it. A
// cell sees the sky along d_k where nothing nearer the sky covers its centre
// (sky_visibility.comp).
#ifndef LPV_SKY_GLSL
#define LPV_SKY_GLSL

#define LPV_SKY_DIRECTIONS 32
#ifndef LPV_MAX_CASCADES
#define LPV_MAX_CASCADES 8  // as frame.glsl, for shaders that do not include it
#endif
// Binding 0 in the depth views, which read nothing else; beside LpvFrame elsewhere.
#ifndef LPV_SKY_BINDING
#define LPV_SKY_BINDING 0
#endif

layout(std140, binding = LPV_SKY_BINDING) uniform LpvSky {
    vec4 cascade[LPV_MAX_CASCADES];  // xyz: centre of the cascade's cube, w: radius r
    vec4 reach[LPV_MAX_CASCADES];    // x: how far the view reaches towards the sky from the
                                     // centre, y: the atlas row the cascade reads, z (element
                                     // t): the cascade whose view row t renders, w: the rows
    vec4 direction[LPV_SKY_DIRECTIONS];  // xyz: unit direction towards the sky, w: solid angle
    uvec4 dims;  // x: directions, y: cascades, z: tile size (texels), w: N
} sky;

int sky_row(int c) { return int(sky.reach[c].y); }
int sky_rows() { return int(sky.reach[0].w); }
// The cascade whose view atlas row t renders.
int sky_row_cascade(int t) { return int(sky.reach[t].z); }

// An orthonormal frame (u, v) across direction d.
void sky_frame(vec3 d, out vec3 u, out vec3 v) {
    vec3 a = abs(d.y) < 0.99 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
    u = normalize(cross(a, d));
    v = cross(d, u);
}

// World position -> (x, y in [-1, 1] across the view, depth in [0, 1]) of cascade c's view along
// direction k.
vec3 sky_project(int c, int k, vec3 world) {
    vec3 d = sky.direction[k].xyz, u, v;
    sky_frame(d, u, v);
    vec3 local = world - sky.cascade[c].xyz;
    float r = sky.cascade[c].w, reach = sky.reach[c].x;
    return vec3(dot(local, u) / r, dot(local, v) / r, (reach - dot(local, d)) / (reach + r));
}

#endif
