#pragma once
// The sample app's settings window, drawn with Dear ImGui (Debian's libimgui-dev): every GI
// setting as a control and the per-node GPU times of the last frames as graphs.
//
// ImGui builds the window's triangles on the CPU; overlay.ui, a render-graph node of ours, draws
// them over the tone-mapped frame. Its vertices, indices and the font atlas (8-bit coverage) go
// through the frame's uniform ring and are read by the shaders as storage buffers: no vertex
// buffer, no texture and no render pass of its own (ImGui's own Vulkan backend wants a
// VkRenderPass; the graph renders with dynamic rendering and blends onto the frame's target as
// the text panel does, shaders/direct/ui.*).
#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/graph/render_graph.hpp"
#include "engine/util/glm.hpp"
#include "samples/renderer.hpp"

struct ImDrawData;

namespace samples {

// Per-node GPU times of the last `frames` frames.
class TimingHistory {
public:
    explicit TimingHistory(size_t frames = 120) : frames_(frames) {}
    void add(const std::vector<NodeTime>& timings);
    // The nodes that ran in any of the kept frames, in the order they first ran, each with its
    // times, oldest first (0 in a frame where it did not run, such as a reusing frame's GI
    // nodes).
    const std::vector<std::string>& nodes() const { return order_; }
    const std::vector<float>& times(const std::string& node) const;
    size_t frames() const { return count_; }

private:
    size_t frames_;
    size_t count_ = 0;
    std::vector<std::string> order_;
    std::map<std::string, std::vector<float>> times_;
};

// What the window controls besides the renderer's settings.
struct UiControls {
    float sun_elevation = 0.0f;          // radians
    float sun_azimuth = 0.0f;            // radians, 0 travels towards -Z
    float sun_irradiance = 3.14159265f;  // W/m^2: the default sky's scale (RenderSettings)
};

// Where each control of the settings window was drawn, by label: x0, y0, x1, y1 in pixels.
using UiLayout = std::map<std::string, glm::vec4>;

// Builds the settings window into the current ImGui frame (between ImGui::NewFrame and
// ImGui::Render), and where each control lies into `layout` if given. Returns whether a control
// changed something.
bool settings_window(RenderSettings& settings, UiControls& controls, const TimingHistory& history,
                     UiLayout* layout = nullptr);

// One ImGui frame's draw lists, copied (ImGui reuses its buffers in the next frame).
struct UiFrame {
    struct Command {
        glm::vec4 clip;  // x0, y0, x1, y1 in pixels
        uint32_t first_index, count, vertex_offset;
    };
    std::vector<uint32_t> vertices;  // ImDrawVert: position (2 floats), uv (2 floats), RGBA8
    std::vector<uint32_t> indices;
    std::vector<Command> commands;  // clip rectangles already in the target's pixels
    glm::vec2 display{0.0f};
    // Vertex positions to the target's pixels: (position - origin) x scale (ImGui's display
    // position and framebuffer scale, 2 on a HiDPI screen).
    glm::vec2 origin{0.0f}, scale{1.0f};
};
std::shared_ptr<const UiFrame> capture_ui(const ImDrawData& data);

// The current ImGui context's font atlas as 8-bit coverage, four texels per word.
struct UiFont {
    uint32_t width = 0, height = 0;
    std::vector<uint32_t> coverage;
};
std::shared_ptr<const UiFont> ui_font();

// Adds overlay.ui, which blends `frame` over `target`; returns the new version of the target.
eng::rg::ImageHandle add_ui(eng::rg::RenderGraph& graph, eng::rg::ImageHandle target,
                            std::shared_ptr<const UiFrame> frame,
                            std::shared_ptr<const UiFont> font);

}  // namespace samples
