# Direct lighting module: G-buffer, cascaded shadow maps, Blinn-Phong shading, compose, tone map.
engine_add_shader(direct/gbuffer.vert)
engine_add_shader(direct/gbuffer.frag)
engine_add_shader(direct/shadow.vert)
engine_add_shader(direct/shade.comp)
engine_add_shader(direct/compose.comp)
engine_add_shader(direct/compose.comp VARIANT indirect DEFINES WITH_INDIRECT=1)
engine_add_shader(direct/fullscreen.vert)
engine_add_shader(direct/tonemap.frag)
