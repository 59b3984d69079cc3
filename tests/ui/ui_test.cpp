// The sample app's settings window (samples/ui.hpp): a control for every setting, a click that
// changes one setting and no other, the per-node time history, and overlay.ui drawing the window
// over a frame with no validation message.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cmath>

#include "direct/direct_lighting.hpp"
#include "engine/graph/executor.hpp"
#include "engine/graph/readback.hpp"
#include "engine/image/image_files.hpp"
#include "gpu_fixture.hpp"
#include "samples/ui.hpp"

namespace eng::test {
namespace {

constexpr float kWidth = 800.0f, kHeight = 600.0f;

class Ui : public GpuTest {
protected:
    void SetUp() override {
        GpuTest::SetUp();
        ImGui::CreateContext();
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;
        io.DisplaySize = ImVec2(kWidth, kHeight);
        io.DeltaTime = 1.0f / 60.0f;
        font_ = samples::ui_font();  // builds the atlas
        history_.add({{"lpv.rsm", 12.0}, {"lpv.resolve", 30.0}});
        history_.add({{"lpv.resolve", 28.0}});
    }
    void TearDown() override {
        ImGui::DestroyContext();
        GpuTest::TearDown();
    }
    // One frame of the window with the mouse at `mouse` and the left button down or up.
    bool frame(samples::RenderSettings& s, glm::vec2 mouse = glm::vec2(-1.0f), bool down = false) {
        ImGuiIO& io = ImGui::GetIO();
        io.MousePos = ImVec2(mouse.x, mouse.y);
        io.MouseDown[0] = down;
        ImGui::NewFrame();
        layout_.clear();
        const bool changed = samples::settings_window(s, controls_, history_, &layout_);
        ImGui::Render();
        return changed;
    }

    samples::UiControls controls_{0.8f, 0.3f, 3.14159265f};
    samples::TimingHistory history_{4};
    samples::UiLayout layout_;
    std::shared_ptr<const samples::UiFont> font_;
};

TEST_F(Ui, EverySettingAndExtensionHasAControlAndEveryNodeAGraph) {
    samples::RenderSettings s;
    s.lpv.sky_light = true;  // its radiance shows with it
    frame(s);
    for (const char* label :
         {"sun elevation",     "sun azimuth", "exposure",           "GI on",
          "variant",           "injection",   "propagator",         "propagation",
          "cascades",          "grid",        "propagations",       "RSM size",
          "RSM supersampling", "cell size",   "GI intensity",       "occlusion",
          "emitter mask",      "damping",     "floor volumes",      "reuse volumes",
          "half-res resolve",  "f32 volumes", "sky light",          "sky radiance",
          "fog (1/m)",         "bounces",     "glossy reflections", "translucency",
          "lpv.rsm",           "lpv.resolve"}) {
        ASSERT_TRUE(layout_.count(label)) << label;
        const glm::vec4 r = layout_.at(label);
        EXPECT_GT(r.z, r.x) << label;
        EXPECT_GT(r.w, r.y) << label;
    }
}

TEST_F(Ui, AClickOnACheckboxTurnsItsSettingOnAndNothingElse) {
    samples::RenderSettings s;
    const samples::RenderSettings before = s;
    EXPECT_FALSE(frame(s));
    const glm::vec4 r = layout_.at("glossy reflections");
    const glm::vec2 centre(0.5f * (r.x + r.z), 0.5f * (r.y + r.w));
    ASSERT_LT(centre.y, kHeight) << "the control is inside the display";
    EXPECT_FALSE(frame(s, centre, false));         // the mouse arrives
    frame(s, centre, true);                        // presses
    const bool changed = frame(s, centre, false);  // releases: a click
    frame(s, centre, false);
    EXPECT_TRUE(s.lpv.glossy);
    EXPECT_TRUE(changed) << "the frame of the click reports the change";
    samples::RenderSettings expected = before;
    expected.lpv.glossy = true;
    EXPECT_TRUE(s.lpv == expected.lpv) << "only the glossy reflections changed";
    EXPECT_EQ(s.gi, before.gi);
}

TEST_F(Ui, AnRsmSupersamplingTooWideForItsCascadesFallsBackToAutomatic) {
    // 512^2 VPLs at 4x in 8 cascades would be a 16384-texel tile row, which lpv::validate
    // refuses: the window sets automatic (which fits) and reports the change.
    samples::RenderSettings s;
    s.lpv.rsm_size = 512;
    s.lpv.cascades = 4;
    s.lpv.rsm_supersample = 4;  // 8192 wide: kept
    EXPECT_FALSE(frame(s));
    EXPECT_EQ(s.lpv.rsm_supersample, 4u);
    s.lpv.cascades = 8;
    EXPECT_TRUE(frame(s));
    EXPECT_EQ(s.lpv.rsm_supersample, 0u);
    EXPECT_NO_THROW(lpv::validate(s.lpv));
}

TEST_F(Ui, TheTimingHistoryKeepsTheLastFramesWithZeroWhereANodeDidNotRun) {
    samples::TimingHistory h(3);
    h.add({{"a", 1.0}, {"b", 2.0}});
    h.add({{"a", 3.0}});
    h.add({{"a", 5.0}, {"b", 6.0}});
    h.add({{"a", 7.0}});
    EXPECT_EQ(h.frames(), 3u);
    EXPECT_EQ(h.nodes(), (std::vector<std::string>{"a", "b"}));
    EXPECT_EQ(h.times("a"), (std::vector<float>{3.0f, 5.0f, 7.0f}));
    EXPECT_EQ(h.times("b"), (std::vector<float>{0.0f, 6.0f, 0.0f}));
    EXPECT_TRUE(h.times("c").empty());
    // Three frames without b: it is forgotten.
    for (int i = 0; i < 3; ++i) h.add({{"a", 1.0}});
    EXPECT_EQ(h.nodes(), (std::vector<std::string>{"a"}));
    EXPECT_TRUE(h.times("b").empty());
}

class UiScale : public Ui, public ::testing::WithParamInterface<float> {};

TEST_P(UiScale, OverlayUiDrawsTheWindowOverTheFrameAndNothingElse) {
    // At a framebuffer scale of 2 (a HiDPI screen) ImGui lays out half the pixels and the
    // window covers twice as many of the target's.
    const float scale = GetParam();
    // A target wider than the window at both scales (it is 420 units wide, 840 pixels at scale
    // 2), so that there are pixels beside it to stay black.
    const float width = 1280.0f, height = 720.0f;
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(width / scale, height / scale);
    io.DisplayFramebufferScale = ImVec2(scale, scale);
    samples::RenderSettings s;
    frame(s);
    frame(s);  // a window that sizes itself to its contents shows from its second frame
    const std::shared_ptr<const samples::UiFrame> ui = samples::capture_ui(*ImGui::GetDrawData());
    ASSERT_FALSE(ui->commands.empty());
    // overlay.ui's shaders ship with the direct-lighting module (as the text panel's do).
    direct::DirectLightingModule shaders(context());
    rg::RenderGraph graph;
    const auto info =
        rg::ImageInfo::image_2d(VK_FORMAT_R8G8B8A8_SRGB, uint32_t(width), uint32_t(height));
    rg::NodeBuilder clear =
        graph.add_node("clear", rg::NodeKind::Graphics, [](rg::NodeContext&) {});
    const rg::ImageHandle black =
        clear.color(graph.create_image("frame", info), rg::Attachment::cleared());
    const rg::ImageHandle drawn = samples::add_ui(graph, black, ui, font_);
    rg::ImageReadback rb(context(), info, "ui");
    rb.add_to(graph, drawn);
    rg::GraphExecutor executor(context(), pipelines());
    executor.run(graph.compile());
    executor.wait_idle();
    const img::Image image = rb.image();
    img::write_png(output_dir() / ("ui_scale" + std::to_string(int(scale)) + ".png"), image);
    // Inside the window's rectangle (in the target's pixels) against the rest.
    const glm::vec4 box = layout_.at("Settings") * scale;
    double inside = 0.0, outside = 0.0;
    size_t n_inside = 0, n_outside = 0;
    // What was painted, from the pixels: the box of every pixel that is not black.
    glm::vec4 painted(float(image.width), float(image.height), -1.0f, -1.0f);
    for (uint32_t y = 0; y < image.height; ++y) {
        for (uint32_t x = 0; x < image.width; ++x) {
            const float* p = image.at(x, y);
            ASSERT_TRUE(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]));
            const double v = p[0] + p[1] + p[2];
            if (v > 0.0) {
                painted = glm::vec4(glm::min(glm::vec2(painted), glm::vec2(x, y)),
                                    glm::max(glm::vec2(painted.z, painted.w), glm::vec2(x, y)));
            }
            if (x > box.x && x < box.z && y > box.y && y < box.w) {
                inside += v;
                ++n_inside;
            } else if (x > box.z + 1.0f || y > box.w + 1.0f) {
                outside += v;
                ++n_outside;
            }
        }
    }
    std::printf(
        "overlay.ui at scale %.0f: %zu commands, window %.0fx%.0f px, mean %.4f inside, %.4f "
        "outside\n",
        double(scale), ui->commands.size(), double(box.z - box.x), double(box.w - box.y),
        inside / double(n_inside), n_outside ? outside / double(n_outside) : 0.0);
    ASSERT_GT(n_inside, 10000u);
    EXPECT_GT(inside / double(n_inside), 0.01) << "the window and its text are painted";
    ASSERT_GT(n_outside, 100000u);
    EXPECT_EQ(outside, 0.0) << "nothing is painted outside the window";
    // The painted pixels fill the window's rectangle scaled to the target, as far as the target
    // reaches (at scale 2 the window is wider than it): a renderer that ignored the scale would
    // draw half of it.
    std::printf(
        "painted (%.0f, %.0f) .. (%.0f, %.0f), the scaled window (%.0f, %.0f) .. (%.0f, "
        "%.0f)\n",
        double(painted.x), double(painted.y), double(painted.z), double(painted.w), double(box.x),
        double(box.y), double(box.z), double(box.w));
    EXPECT_NEAR(painted.x, box.x, 2.0f);
    EXPECT_NEAR(painted.y, box.y, 2.0f);
    EXPECT_NEAR(painted.z, std::min(box.z, float(image.width - 1)), 2.0f);
    EXPECT_NEAR(painted.w, std::min(box.w, float(image.height - 1)), 2.0f);
}

INSTANTIATE_TEST_SUITE_P(FramebufferScale, UiScale, ::testing::Values(1.0f, 2.0f),
                         [](const ::testing::TestParamInfo<float>& p) {
                             return "x" + std::to_string(int(p.param));
                         });

}  // namespace
}  // namespace eng::test
