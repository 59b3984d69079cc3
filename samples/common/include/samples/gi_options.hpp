#pragma once
// The global-illumination options of the sample programs (lpv_scenes, lpv_score), declared once.
#include "samples/cli.hpp"
#include "samples/renderer.hpp"

namespace samples {

// Adds the "Global illumination" section; the options write into `render` (which must outlive
// the parse).
void add_gi_options(Cli& cli, RenderSettings& render);

}  // namespace samples
