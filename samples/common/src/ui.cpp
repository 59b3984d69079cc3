#include "samples/ui.hpp"

#include <imgui.h>

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "engine/graph/node_context.hpp"

namespace samples {

void TimingHistory::add(const std::vector<NodeTime>& timings) {
    for (const NodeTime& t : timings) {
        if (times_.try_emplace(t.name, std::vector<float>(count_, 0.0f)).second) {
            order_.push_back(t.name);
        }
    }
    // Every node seen gets this frame's time (0 where it did not run).
    for (auto& entry : times_) {
        // Not a structured binding: clang before 16 cannot capture one in a lambda.
        const std::string& name = entry.first;
        std::vector<float>& v = entry.second;
        const auto it = std::find_if(timings.begin(), timings.end(),
                                     [&](const NodeTime& t) { return t.name == name; });
        v.push_back(it == timings.end() ? 0.0f : float(it->ms));
        if (v.size() > frames_) v.erase(v.begin());
    }
    count_ = std::min(count_ + 1, frames_);
    // A node that ran in none of the kept frames is forgotten.
    std::erase_if(order_, [&](const std::string& name) {
        const std::vector<float>& v = times_.at(name);
        if (std::any_of(v.begin(), v.end(), [](float ms) { return ms > 0.0f; })) return false;
        times_.erase(name);
        return true;
    });
}

const std::vector<float>& TimingHistory::times(const std::string& node) const {
    static const std::vector<float> none;
    const auto it = times_.find(node);
    return it == times_.end() ? none : it->second;
}

namespace {

// The window's controls: each draws one ImGui widget, notes where it lies and whether it changed
// something.
struct Controls {
    UiLayout* layout;
    bool changed = false;

    bool note(const char* label, bool did) {
        if (layout) {
            const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
            (*layout)[label] = glm::vec4(lo.x, lo.y, hi.x, hi.y);
        }
        changed |= did;
        return did;
    }
    bool checkbox(const char* label, bool& value) {
        return note(label, ImGui::Checkbox(label, &value));
    }
    bool slider(const char* label, float& value, float lo, float hi, const char* format,
                ImGuiSliderFlags flags = 0) {
        return note(label, ImGui::SliderFloat(label, &value, lo, hi, format, flags));
    }
    bool slider(const char* label, uint32_t& value, int lo, int hi) {
        int v = int(value);
        const bool did = ImGui::SliderInt(label, &v, lo, hi);
        value = uint32_t(std::clamp(v, lo, hi));
        return note(label, did);
    }
    // A combo box over `names`; sets `index` when another is chosen.
    bool combo(const char* label, int& index, const std::vector<std::string>& names) {
        bool did = false;
        if (ImGui::BeginCombo(label, index >= 0 ? names[size_t(index)].c_str() : "(other)")) {
            for (int i = 0; i < int(names.size()); ++i) {
                if (ImGui::Selectable(names[size_t(i)].c_str(), i == index)) {
                    did = i != index;
                    index = i;
                }
            }
            ImGui::EndCombo();
        }
        return note(label, did);
    }
    // A choice of powers of two from lo to hi.
    bool power_of_two(const char* label, uint32_t& value, uint32_t lo, uint32_t hi) {
        std::vector<std::string> names;
        int index = -1;
        for (uint32_t v = lo; v <= hi; v *= 2) {
            if (v == value) index = int(names.size());
            names.push_back(std::to_string(v));
        }
        if (!combo(label, index, names)) return false;
        value = lo << index;
        return true;
    }
};

}  // namespace

bool settings_window(RenderSettings& s, UiControls& c, const TimingHistory& history,
                     UiLayout* layout) {
    Controls ui{layout};
    ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(420, 0), ImGuiCond_FirstUseEver);
    ImGui::Begin("Settings");
    if (ImGui::CollapsingHeader("Sun and exposure", ImGuiTreeNodeFlags_DefaultOpen)) {
        float elevation = glm::degrees(c.sun_elevation), azimuth = glm::degrees(c.sun_azimuth);
        if (ui.slider("sun elevation", elevation, 1.0f, 90.0f, "%.0f deg")) {
            c.sun_elevation = glm::radians(elevation);
        }
        if (ui.slider("sun azimuth", azimuth, -180.0f, 180.0f, "%.0f deg")) {
            c.sun_azimuth = glm::radians(azimuth);
        }
        ui.slider("exposure", s.tonemap.exposure, 0.05f, 20.0f, "%.2f",
                  ImGuiSliderFlags_Logarithmic);
    }
    lpv::Settings& gi = s.lpv;
    if (ImGui::CollapsingHeader("Global illumination", ImGuiTreeNodeFlags_DefaultOpen)) {
        ui.checkbox("GI on", s.gi);
        const std::vector<std::string>& variants = lpv::variant_names();
        int variant = int(std::find(variants.begin(), variants.end(), lpv::variant_name(gi)) -
                          variants.begin());
        if (variant == int(variants.size())) variant = -1;  // another pairing
        if (ui.combo("variant", variant, variants)) {
            lpv::apply_variant(gi, variants[size_t(variant)]);
        }
        std::vector<std::string> injections, propagators;
        for (lpv::Injection i : lpv::all_injections()) injections.push_back(lpv::to_string(i));
        for (lpv::Propagator p : lpv::all_propagators()) propagators.push_back(lpv::to_string(p));
        int injection = int(gi.injection), propagator = int(gi.propagator);
        if (ui.combo("injection", injection, injections)) {
            gi.injection = lpv::all_injections()[size_t(injection)];
        }
        if (ui.combo("propagator", propagator, propagators)) {
            gi.propagator = lpv::all_propagators()[size_t(propagator)];
        }
        int mode = int(gi.propagation);
        if (ui.combo("propagation", mode, {"standard", "pencil", "direction-preserving"})) {
            gi.propagation = lpv::Propagation(mode);
        }
        ui.slider("cascades", gi.cascades, 1, 8);
        ui.power_of_two("grid", gi.grid, 8, 128);
        ui.slider("propagations", gi.propagations, 0, 64);
        ui.power_of_two("RSM size", gi.rsm_size, 16, 512);
        // Rendered RSM texels per VPL per axis, 0 for automatic (at least 256^2 per cascade). A
        // factor that would make the tile row wider than lpv::validate allows falls back to it.
        {
            int k = int(gi.rsm_supersample);
            const bool did =
                ImGui::SliderInt("RSM supersampling", &k, 0, 8, k == 0 ? "auto" : "%dx");
            gi.rsm_supersample = uint32_t(std::clamp(k, 0, 8));
            ui.note("RSM supersampling", did);
        }
        if (lpv::rsm_render_size(gi) * gi.cascades > lpv::kMaxRsmRowTexels) {
            gi.rsm_supersample = 0;
            ui.changed = true;
        }
        // The finest cascade's cell; 0 sizes it from the scene.
        ui.note("cell size", ImGui::DragFloat("cell size", &gi.cell_size, 0.01f, 0.0f, 100.0f,
                                              gi.cell_size > 0.0f ? "%.2f m" : "auto"));
        ui.slider("GI intensity", gi.intensity, 0.0f, 4.0f, "%.2f");
        ui.checkbox("occlusion", gi.occlusion);
        ImGui::SameLine();
        ui.checkbox("emitter mask", gi.emitter_mask);
        ImGui::SameLine();
        ui.checkbox("damping", gi.damping);
        ImGui::SameLine();
        ui.checkbox("floor volumes", gi.floor_volumes);
        ui.checkbox("reuse volumes", gi.reuse);
        ImGui::SameLine();
        bool half = gi.resolve == lpv::Resolve::Half, f32 = gi.format == lpv::VolumeFormat::Float32;
        if (ui.checkbox("half-res resolve", half)) {
            gi.resolve = half ? lpv::Resolve::Half : lpv::Resolve::Full;
        }
        ImGui::SameLine();
        if (ui.checkbox("f32 volumes", f32)) {
            gi.format = f32 ? lpv::VolumeFormat::Float32 : lpv::VolumeFormat::Float16;
        }
    }
    if (ImGui::CollapsingHeader("Extensions", ImGuiTreeNodeFlags_DefaultOpen)) {
        ui.checkbox("sky light", gi.sky_light);
        if (gi.sky_light) {
            // The renderer's default sky until one is chosen here.
            glm::vec3 sky = s.sky_radiance.value_or(0.05f * c.sun_irradiance * kDefaultSkyColour);
            if (ui.note("sky radiance",
                        ImGui::ColorEdit3("sky radiance", &sky.x,
                                          ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR))) {
                s.sky_radiance = glm::max(sky, glm::vec3(0.0f));
            }
        }
        ui.slider("fog (1/m)", gi.fog, 0.0f, 0.2f, "%.3f");
        ui.slider("bounces", gi.bounces, 1, 4);
        ui.checkbox("glossy reflections", gi.glossy);
        ImGui::SameLine();
        ui.checkbox("translucency", gi.translucency);
    }
    if (ImGui::CollapsingHeader("GPU time per node (ms)", ImGuiTreeNodeFlags_DefaultOpen)) {
        float total = 0.0f;
        for (const std::string& node : history.nodes()) {
            const std::vector<float>& t = history.times(node);
            if (t.empty()) continue;
            const float peak = *std::max_element(t.begin(), t.end());
            total += t.back();
            char now[32];
            std::snprintf(now, sizeof(now), "%.1f", double(t.back()));
            ImGui::PlotLines(node.c_str(), t.data(), int(t.size()), 0, now, 0.0f,
                             std::max(peak, 0.1f), ImVec2(0, 28));
            ui.note(node.c_str(), false);
        }
        ImGui::Text("GPU total %.1f ms over %zu nodes", double(total), history.nodes().size());
    }
    if (layout) {  // the window itself
        const ImVec2 p = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
        (*layout)["Settings"] = glm::vec4(p.x, p.y, p.x + size.x, p.y + size.y);
    }
    ImGui::End();
    return ui.changed;
}

std::shared_ptr<const UiFrame> capture_ui(const ImDrawData& data) {
    auto f = std::make_shared<UiFrame>();
    f->display = {data.DisplaySize.x, data.DisplaySize.y};
    f->origin = {data.DisplayPos.x, data.DisplayPos.y};
    if (data.FramebufferScale.x > 0.0f && data.FramebufferScale.y > 0.0f) {
        f->scale = {data.FramebufferScale.x, data.FramebufferScale.y};
    }
    static_assert(sizeof(ImDrawVert) == 5 * sizeof(uint32_t), "ImDrawVert: pos, uv, col");
    for (int l = 0; l < data.CmdListsCount; ++l) {
        const ImDrawList& list = *data.CmdLists[l];
        const uint32_t vertex_base = uint32_t(f->vertices.size() / 5);
        const uint32_t index_base = uint32_t(f->indices.size());
        const size_t words = size_t(list.VtxBuffer.Size) * 5;
        f->vertices.resize(f->vertices.size() + words);
        std::memcpy(f->vertices.data() + f->vertices.size() - words, list.VtxBuffer.Data,
                    words * sizeof(uint32_t));
        for (int i = 0; i < list.IdxBuffer.Size; ++i) f->indices.push_back(list.IdxBuffer[i]);
        for (int k = 0; k < list.CmdBuffer.Size; ++k) {
            const ImDrawCmd& cmd = list.CmdBuffer[k];
            if (cmd.UserCallback != nullptr || cmd.ElemCount == 0) continue;
            const glm::vec2 lo = (glm::vec2(cmd.ClipRect.x, cmd.ClipRect.y) - f->origin) * f->scale;
            const glm::vec2 hi = (glm::vec2(cmd.ClipRect.z, cmd.ClipRect.w) - f->origin) * f->scale;
            f->commands.push_back({glm::vec4(lo, hi), index_base + cmd.IdxOffset, cmd.ElemCount,
                                   vertex_base + cmd.VtxOffset});
        }
    }
    return f;
}

std::shared_ptr<const UiFont> ui_font() {
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    ImGui::GetIO().Fonts->GetTexDataAsAlpha8(&pixels, &w, &h);
    auto f = std::make_shared<UiFont>();
    f->width = uint32_t(w);
    f->height = uint32_t(h);
    f->coverage.assign((size_t(w) * size_t(h) + 3) / 4, 0u);
    std::memcpy(f->coverage.data(), pixels, size_t(w) * size_t(h));
    return f;
}

eng::rg::ImageHandle add_ui(eng::rg::RenderGraph& graph, eng::rg::ImageHandle target,
                            std::shared_ptr<const UiFrame> frame,
                            std::shared_ptr<const UiFont> font) {
    eng::rg::NodeBuilder b = graph.add_node(
        "overlay.ui", eng::rg::NodeKind::Graphics,
        [frame, font, target](eng::rg::NodeContext& ctx) {
            if (frame->commands.empty()) return;
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "direct/ui.vert";
            desc.fragment = "direct/ui.frag";
            desc.blend = {eng::vk::blend_alpha()};
            const auto vertices =
                ctx.uniform_bytes(frame->vertices.data(), frame->vertices.size() * 4);
            const auto indices =
                ctx.uniform_bytes(frame->indices.data(), frame->indices.size() * 4);
            const auto atlas = ctx.uniform_bytes(font->coverage.data(), font->coverage.size() * 4);
            ctx.bind(ctx.graphics_pipeline(desc), {{0, vertices}, {1, indices}, {2, atlas}});
            const VkExtent3D extent = ctx.info(target).extent;
            for (const UiFrame::Command& c : frame->commands) {
                // Clipped to the target; a command clipped away draws nothing.
                const glm::vec2 lo = glm::max(glm::vec2(c.clip), glm::vec2(0.0f));
                const glm::vec2 hi = glm::min(glm::vec2(c.clip.z, c.clip.w),
                                              glm::vec2(float(extent.width), float(extent.height)));
                if (hi.x <= lo.x || hi.y <= lo.y) continue;
                const VkRect2D scissor{
                    {int32_t(lo.x), int32_t(lo.y)},
                    {uint32_t(hi.x - float(int32_t(lo.x))), uint32_t(hi.y - float(int32_t(lo.y)))}};
                vkCmdSetScissor(ctx.cmd(), 0, 1, &scissor);
                struct {
                    glm::vec2 target;
                    uint32_t first_index, vertex_offset;
                    uint32_t atlas_width, atlas_height;
                    glm::vec2 origin, scale;
                } push{glm::vec2(float(extent.width), float(extent.height)),
                       c.first_index,
                       c.vertex_offset,
                       font->width,
                       font->height,
                       frame->origin,
                       frame->scale};
                ctx.push(push);
                ctx.draw(c.count);
            }
        });
    return b.color(target, eng::rg::Attachment::blended(eng::rg::LoadOp::Load));
}

}  // namespace samples
