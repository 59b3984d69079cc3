#include "samples/renderer.hpp"

#include <algorithm>
#include <cstdio>

#include "engine/graph/compiler.hpp"
#include "engine/scene/builtin.hpp"
#include "engine/scene/gltf.hpp"
#include "engine/util/error.hpp"
#include "samples/overlay.hpp"
#include "samples/ui.hpp"

namespace samples {

namespace names = direct::names;

eng::scene::Scene load_scene(const std::string& name, const eng::scene::LoadOptions& options) {
    for (const auto& n : eng::scene::builtin_scene_names()) {
        if (n == name) return eng::scene::make_builtin_scene(name);
    }
    const std::filesystem::path p(name);
    std::error_code ec;
    if (p.extension() == ".gltf" || p.extension() == ".glb" || std::filesystem::exists(p, ec)) {
        eng::scene::Scene scene = eng::scene::load_gltf(p, options);
        for (const std::string& w : scene.warnings) {
            std::fprintf(stderr, "warning: %s: %s\n", p.string().c_str(), w.c_str());
        }
        return scene;
    }
    return eng::scene::make_builtin_scene(name);  // throws, listing the built-in names
}

const std::vector<std::string>& layer_names() {
    static const std::vector<std::string> layers{"final",  "ldr",    "direct", "indirect",
                                                 "albedo", "normal", "depth"};
    return layers;
}

const char* layer_resource(const std::string& layer) {
    if (layer == "final") return names::kFrameHdr;
    if (layer == "ldr") return names::kFrameLdr;
    if (layer == "direct") return names::kDirect;
    if (layer == "indirect") return names::kIndirect;
    if (layer == "albedo") return names::kAlbedo;
    if (layer == "normal") return names::kNormal;
    if (layer == "depth") return names::kDepth;
    // Any other image on the frame's blackboard, by its name ("lpv.rsm.flux", "lpv.injected.r").
    if (layer.find('.') != std::string::npos) return layer.c_str();
    std::string known;
    for (const auto& l : layer_names()) known += (known.empty() ? "" : ", ") + l;
    eng::fail("unknown layer '{}'; layers are: {}", layer, known);
}

Renderer::Renderer(eng::vk::Context& context, const eng::scene::Scene& scene) : context_(context) {
    shaders_ = std::make_unique<eng::vk::ShaderLibrary>(context);
    pipelines_ = std::make_unique<eng::vk::PipelineCache>(context, *shaders_);
    executor_ = std::make_unique<eng::rg::GraphExecutor>(context, *pipelines_);
    gpu_scene_ = std::make_unique<eng::scene::GpuScene>(context, scene);
    direct_ = &registry_.add<direct::DirectLightingModule>(context);
    lpv_ = &registry_.add<lpv::LpvModule>(context);
}

eng::vk::DeviceRequirements Renderer::requirements() {
    return lpv::device_requirements();
}

Renderer::~Renderer() {
    // A destructor must not throw: a lost device was reported by the call that met it, and the
    // executor no longer waits on one.
    try {
        executor_->wait_idle();
    } catch (const std::exception&) {
    }
}

void Renderer::render(const eng::scene::Camera& camera, const eng::scene::DirectionalLight& sun,
                      const std::vector<std::string>& capture, const Target* target) {
    const VkExtent2D size{settings.width, settings.height};
    const float aspect = float(size.width) / float(size.height);
    direct_->shadows = settings.shadows;
    direct_->tonemap = settings.tonemap;
    const eng::scene::CameraMatrices matrices = eng::scene::camera_matrices(camera, aspect);
    direct_->set_frame({gpu_scene_.get(), matrices, sun, size});

    // The previous frame's graph may still be executing: keep it alive until this one is built.
    auto graph = std::make_unique<eng::rg::RenderGraph>();
    registry_.build(*graph, "direct", "default");
    if (settings.gi) {
        // The GI's typed route (LpvModule::add: the configured injection and propagator; the
        // registry's stages do the same by name, tests/lpv_gpu/host_contract_test.cpp). A frame
        // that reads the GI's intermediate volumes, or times extra GI nodes, builds them even
        // where Settings::reuse would keep the last ones.
        lpv_->settings = settings.lpv;
        lpv::FrameInputs in;
        in.scene = gpu_scene_.get();
        in.camera = matrices;
        in.sun = sun;
        in.sky_radiance =
            settings.sky_radiance.value_or(0.05f * sun.irradiance * kDefaultSkyColour);
        in.resolution = size;
        const std::string internal = lpv_->instance().name + ".";
        in.rebuild = !settings.extra_nodes.empty();
        for (const std::string& layer : capture) {
            if (layer.starts_with(internal) && !layer.starts_with(internal + "accum.")) {
                in.rebuild = true;
            }
        }
        lpv_->add(*graph, in);
    }
    for (const std::string& node : settings.extra_nodes) {
        registry_.build_node(*graph, node);
        for (const std::string& output : registry_.node(node).outputs) {
            graph->mark_output(graph->blackboard().image(output));
        }
    }
    if (target) {
        graph->blackboard().put(names::kFrameTarget,
                                graph->import_image("frame.target", target->image));
    }
    if (settings.gi && settings.lpv.fog > 0.0f) {
        // The fog goes between the compose and the tone map.
        registry_.build_node(*graph, "direct.compose");
        lpv_->add_fog(*graph);
        registry_.build_node(*graph, "direct.tonemap");
    } else {
        registry_.build(*graph, "output", "tonemap");
    }
    if (target && !target->panel.empty()) {
        auto& bb = graph->blackboard();
        const float scale = target->image.info.extent.width >= 1000 ? 2.0f : 1.0f;
        bb.put(names::kFrameLdr,
               add_text_panel(*graph, bb.image(names::kFrameLdr), target->panel, scale));
    }
    if (target && target->ui && target->ui_font) {
        auto& bb = graph->blackboard();
        bb.put(names::kFrameLdr,
               add_ui(*graph, bb.image(names::kFrameLdr), target->ui, target->ui_font));
    }

    // The frame's result: without this, culling would rightly remove everything in headless
    // mode, where frame.ldr is a transient nobody reads.
    graph->mark_output(graph->blackboard().image(names::kFrameLdr));
    captured_ = capture;
    for (const std::string& layer : capture) {
        const char* resource = layer_resource(layer);
        if (!graph->blackboard().has(resource)) {
            std::string names;
            for (const std::string& n : graph->blackboard().names()) {
                names += (names.empty() ? "" : ", ") + n;
            }
            eng::fail("layer '{}' ({}) is not produced by this frame{}; its blackboard has: {}",
                      layer, resource, settings.gi ? "" : " (the GI is off)", names);
        }
        const eng::rg::ImageHandle h = graph->blackboard().image(resource);
        const eng::rg::ImageInfo& info = graph->resource(h.index).image;
        auto& rb = readbacks_[layer];
        if (!rb || !(rb->info() == info)) {
            executor_->wait_idle();  // the old buffer may belong to a frame in flight
            rb = std::make_unique<eng::rg::ImageReadback>(context_, info, layer);
        }
        rb->add_to(*graph, h);
    }
    auto compiled = std::make_unique<eng::rg::CompiledGraph>(graph->compile());
    if (target) {
        executor_->submit(*compiled, target->sync);
    } else {
        executor_->run(*compiled);
    }
    // Safe to drop the older graph now: submit() waited for the frame slot it used.
    last_graph_ = std::move(graph);
    last_compiled_ = std::move(compiled);
}

eng::img::Image Renderer::layer(const std::string& name) const {
    return readback(name).image();
}

const eng::rg::ImageReadback& Renderer::readback(const std::string& name) const {
    auto it = readbacks_.find(name);
    if (it == readbacks_.end() ||
        std::find(captured_.begin(), captured_.end(), name) == captured_.end()) {
        eng::fail("layer '{}' was not captured in the last frame", name);
    }
    return *it->second;
}

std::vector<NodeTime> Renderer::timings() const {
    std::vector<NodeTime> out;
    for (const auto& t : executor_->timings()) out.push_back({t.name, t.ms});
    return out;
}

std::string Renderer::dump_text() const {
    if (!last_compiled_) return {};
    const auto ms = executor_->timings_by_node(last_graph_->node_count());
    return eng::rg::dump_text(*last_compiled_, &ms);
}

std::string Renderer::dump_graphviz() const {
    return last_compiled_ ? eng::rg::dump_graphviz(*last_compiled_) : std::string{};
}

}  // namespace samples
