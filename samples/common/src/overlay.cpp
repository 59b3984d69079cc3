#include "samples/overlay.hpp"

#include <stb_easy_font.h>

#include <cstring>

#include "engine/graph/node_context.hpp"

namespace samples {

eng::rg::ImageHandle add_text_panel(eng::rg::RenderGraph& graph, eng::rg::ImageHandle target,
                                    const std::vector<std::string>& lines, float scale) {
    // stb_easy_font writes 4 vertices per quad: x, y, z (floats) and 4 colour bytes.
    struct Vertex {
        float x, y, z;
        uint8_t rgba[4];
    };
    std::vector<Vertex> quads;
    float width = 0.0f, height = 0.0f;
    std::vector<Vertex> text(40000);
    for (size_t i = 0; i < lines.size(); ++i) {
        std::string line = lines[i];
        unsigned char white[4] = {235, 235, 235, 255};
        const int n = stb_easy_font_print(4.0f, 4.0f + 10.0f * float(i), line.data(), white,
                                          text.data(), int(text.size() * sizeof(Vertex)));
        quads.insert(quads.end(), text.begin(), text.begin() + n * 4);
        width = std::max(width, float(stb_easy_font_width(line.data())) + 8.0f);
        height = 8.0f + 10.0f * float(i + 1);
    }
    // Background first, so the text blends over it.
    const uint8_t bg[4] = {0, 0, 0, 160};
    std::vector<Vertex> all = {{0, 0, 0, {bg[0], bg[1], bg[2], bg[3]}},
                               {width, 0, 0, {bg[0], bg[1], bg[2], bg[3]}},
                               {width, height, 0, {bg[0], bg[1], bg[2], bg[3]}},
                               {0, height, 0, {bg[0], bg[1], bg[2], bg[3]}}};
    all.insert(all.end(), quads.begin(), quads.end());

    auto bytes = std::make_shared<std::vector<Vertex>>(std::move(all));
    eng::rg::NodeBuilder b = graph.add_node(
        "overlay.panel", eng::rg::NodeKind::Graphics,
        [bytes, target, scale](eng::rg::NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "direct/overlay.vert";
            desc.fragment = "direct/overlay.frag";
            desc.blend = {eng::vk::blend_alpha()};
            const auto slice = ctx.uniform_bytes(bytes->data(), bytes->size() * sizeof(Vertex));
            ctx.bind(ctx.graphics_pipeline(desc), {{0, slice}});
            const auto& info = ctx.info(target);
            struct {
                float w, h, ox, oy, scale;
            } push{float(info.extent.width), float(info.extent.height), 8.0f, 8.0f, scale};
            ctx.push(push);
            ctx.draw(uint32_t(bytes->size() / 4 * 6));
        });
    return b.color(target, eng::rg::Attachment::blended(eng::rg::LoadOp::Load));
}

}  // namespace samples
