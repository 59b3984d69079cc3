// Point rendering into the 2D-array (layered) views of the volumes, for the graphics injection
// and scatter propagation: the render target is (N * cascades) x N pixels, N layers, so volume
// texel (x, y, z) is pixel (x, y) of layer z. Needs lpv/frame.glsl.
#ifndef LPV_LAYERED_GLSL
#define LPV_LAYERED_GLSL

// Clip position of the centre of pixel texel.xy: a point there (size 1, the default when the
// geometry shader does not write gl_PointSize) covers exactly that pixel. The viewport is the
// whole target with y down, so NDC -1 is pixel 0 on both axes.
vec4 lpv_point_position(ivec3 texel) {
    vec2 size = vec2(float(lpv_n() * lpv_cascades()), float(lpv_n()));
    return vec4((vec2(texel.xy) + 0.5) / size * 2.0 - 1.0, 0.0, 1.0);
}

#endif
