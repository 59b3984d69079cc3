# LPV shaders. math_check.comp exists only to prove at build time that the maths header shared with
# the C++ reference (include/lpv/lpv_math.h) compiles as GLSL.
engine_add_shader(lpv/math_check.comp)
