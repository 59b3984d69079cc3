#pragma once
// The frame the sample app, the benchmark and the image tests render: direct lighting (G-buffer,
// cascaded shadows, Blinn-Phong), optionally global illumination, compose and tone map. It shows
// how a host engine composes modules: each stage is a variant built from the registry by name.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "direct/direct_lighting.hpp"
#include "engine/graph/executor.hpp"
#include "engine/graph/readback.hpp"
#include "engine/module/registry.hpp"
#include "engine/scene/camera.hpp"
#include "engine/scene/gltf.hpp"
#include "engine/scene/gpu_scene.hpp"
#include "lpv/lpv_module.hpp"

namespace samples {

// Layers that can be captured: name -> blackboard resource.
//   direct, indirect, albedo, normal, depth, final (HDR), ldr (tone-mapped, 8-bit sRGB)
// A built-in scene by name, else a .gltf/.glb file (errors name the built-ins and the file).
// The loader's warnings (a skipped point light, a missing texture) go to stderr, one a line.
eng::scene::Scene load_scene(const std::string& name, const eng::scene::LoadOptions& options = {});

const std::vector<std::string>& layer_names();
const char* layer_resource(const std::string& layer);

// The colour of the default sky (RenderSettings::sky_radiance), luminance 1.
inline constexpr glm::vec3 kDefaultSkyColour{0.815f, 1.019f, 1.359f};

struct RenderSettings {
    uint32_t width = 1280;
    uint32_t height = 720;
    direct::ShadowSettings shadows;
    direct::ToneMapSettings tonemap;
    bool gi = true;
    lpv::Settings lpv;
    // The uniform sky that lpv.sky_light lights with, W/(m^2 sr) per channel; none: a pale blue
    // sky of 0.05x the sun's irradiance in luminance (kDefaultSkyColour), about 16 % of the sun's
    // light on an open floor, as a clear day's.
    std::optional<glm::vec3> sky_radiance;
    // Node factories built after the GI stage whose outputs are kept although nothing reads
    // them (the benchmark times compute and graphics injection in one frame this way).
    std::vector<std::string> extra_nodes;
};

struct UiFrame;  // samples/ui.hpp
struct UiFont;

struct NodeTime {
    std::string name;
    double ms = 0.0;
};

class Renderer {
public:
    Renderer(eng::vk::Context& context, const eng::scene::Scene& scene);
    ~Renderer();

    // What the renderer's modules need from the device: create the Context with this.
    static eng::vk::DeviceRequirements requirements();

    eng::mod::Registry& registry() { return registry_; }
    direct::DirectLightingModule& direct() { return *direct_; }
    lpv::LpvModule& lpv() { return *lpv_; }
    eng::vk::Context& context() { return context_; }
    eng::vk::PipelineCache& pipelines() { return *pipelines_; }
    eng::rg::GraphExecutor& executor() { return *executor_; }
    const eng::scene::GpuScene& gpu_scene() const { return *gpu_scene_; }

    RenderSettings settings;

    // Where the tone-mapped frame goes in windowed mode, and the semaphores of its submission.
    struct Target {
        eng::rg::ImportedImage image;
        eng::rg::SubmitSync sync;
        std::vector<std::string> panel;  // text drawn over the frame (timings, settings)
        // The settings window's draw data and font (samples/ui.hpp), drawn over the frame.
        std::shared_ptr<const UiFrame> ui;
        std::shared_ptr<const UiFont> ui_font;
    };

    // Builds the frame's graph (direct lighting, the GI stage "gi" with settings.lpv.variant when
    // settings.gi is on, compose and tone map; a readback node per layer in `capture`), compiles
    // and submits it. Without a target it renders into a transient image and waits for the frame
    // (headless); with one it returns after submitting (the caller presents).
    void render(const eng::scene::Camera& camera, const eng::scene::DirectionalLight& sun,
                const std::vector<std::string>& capture = {}, const Target* target = nullptr);

    // After the frame finished: a captured layer as linear RGBA (throws if not captured).
    eng::img::Image layer(const std::string& name) const;
    // The raw texels of a captured layer (3D volumes: all slices, x fastest).
    const eng::rg::ImageReadback& readback(const std::string& name) const;
    std::vector<NodeTime> timings() const;
    // Text dump of the last compiled graph with the last GPU times.
    std::string dump_text() const;
    std::string dump_graphviz() const;

private:
    eng::vk::Context& context_;
    std::unique_ptr<eng::vk::ShaderLibrary> shaders_;
    std::unique_ptr<eng::vk::PipelineCache> pipelines_;
    std::unique_ptr<eng::rg::GraphExecutor> executor_;
    std::unique_ptr<eng::scene::GpuScene> gpu_scene_;
    eng::mod::Registry registry_{&context_};
    direct::DirectLightingModule* direct_ = nullptr;
    lpv::LpvModule* lpv_ = nullptr;
    std::map<std::string, std::unique_ptr<eng::rg::ImageReadback>> readbacks_;
    std::vector<std::string> captured_;
    std::unique_ptr<eng::rg::RenderGraph> last_graph_;
    std::unique_ptr<eng::rg::CompiledGraph> last_compiled_;
};

}  // namespace samples
