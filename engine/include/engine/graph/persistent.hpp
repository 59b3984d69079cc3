#pragma once
// A resource the engine keeps across frames (a history buffer, a volume that is only partly
// rebuilt each frame): it owns its image and remembers the state the last frame left it in, so
// each frame's graph imports it with the right initial state (Lifetime::Persistent: never
// aliased, its writers never culled). Contents start zeroed.
//
//   PersistentImage history(context, info, "history");
//   ... each frame:
//   ImageHandle h = history.import_to(graph);        // version 0: last frame's contents
//   ... nodes read / modify h ...
//   CompiledGraph compiled = graph.compile();
//   history.frame_compiled(compiled);                 // remember where this frame leaves it
//   executor.submit(compiled);
#include <string>

#include "engine/graph/compiler.hpp"
#include "engine/vk/resources.hpp"

namespace eng::rg {

class PersistentImage {
public:
    // `info.extra_usage` must hold every usage the frames will declare (the image exists
    // before any graph derives them); storage and sampled are always included.
    PersistentImage(vk::Context& context, const ImageInfo& info, std::string name);

    ImageHandle import_to(RenderGraph& graph);
    void frame_compiled(const CompiledGraph& compiled);

    const vk::Image& image() const { return image_; }
    const ResourceState& state() const { return state_; }

private:
    vk::Image image_;
    ImageInfo info_;
    std::string name_;
    ResourceState state_;
    uint32_t resource_ = kNone;
    const RenderGraph* graph_ = nullptr;
};

}  // namespace eng::rg
