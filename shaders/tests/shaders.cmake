# Shaders used by the engine's own tests.
engine_add_shader(tests/fill.comp)
engine_add_shader(tests/fill.comp VARIANT scaled DEFINES FILL_SCALE=3.0)
engine_add_shader(tests/triangle.vert)
engine_add_shader(tests/triangle.frag)
engine_add_shader(tests/slices.vert)
engine_add_shader(tests/slices.geom)
engine_add_shader(tests/slices.frag)
engine_add_shader(tests/sum.comp)
