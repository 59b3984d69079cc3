#pragma once
// The global-illumination options of the sample programs (lpv_scenes, lpv_score), declared once.
#include "samples/cli.hpp"
#include "samples/renderer.hpp"

namespace samples {

// Adds the "Global illumination" section; the options write into `render` (which must outlive
// the parse).
void add_gi_options(Cli& cli, RenderSettings& render);

// A --cell-size given for `scene`: an error where the scene spans under 2 finest cells (the LPV
// cannot move light within it), a warning on stderr where the coarsest cascade is narrower than
// the scene (what lies beyond it around the camera gets no indirect light).
void check_cell_size(const RenderSettings& render, const eng::scene::Scene& scene);

}  // namespace samples
