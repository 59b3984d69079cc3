#pragma once
// An on-screen text panel (per-node timings, settings, keys) drawn over the tone-mapped frame
// with stb_easy_font's quads.
#include <string>
#include <vector>

#include "engine/graph/render_graph.hpp"

namespace samples {

// Adds a node that blends `lines` over `target` (top-left, dark background); returns the new
// version of the target.
eng::rg::ImageHandle add_text_panel(eng::rg::RenderGraph& graph, eng::rg::ImageHandle target,
                                    const std::vector<std::string>& lines, float scale = 2.0f);

}  // namespace samples
