// lpv_scenes: renders a scene with direct light (and GI once enabled), headless or in a window,
// printing per-node GPU timings. See --help.
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "engine/image/image_files.hpp"
#include "engine/platform/swapchain.hpp"
#include "engine/platform/window.hpp"
#include "engine/scene/builtin.hpp"
#include "engine/scene/camera.hpp"
#include "engine/scene/gltf.hpp"
#include "engine/util/error.hpp"
#include "engine/vk/check.hpp"
#include "engine/vk/context.hpp"
#include "samples/cli.hpp"
#include "samples/gi_options.hpp"
#include "samples/output.hpp"
#include "samples/renderer.hpp"
#include "samples/timing_stats.hpp"
#include "samples/ui.hpp"

namespace {

using samples::Cli;

enum class Mode { Auto, Headless, Window };

struct Options {
    std::string scene = "atrium";
    uint32_t width = 1280;
    uint32_t height = 720;
    uint32_t frames = 3;
    std::optional<std::vector<float>> camera;  // px, py, pz, tx, ty, tz
    std::optional<float> fov_degrees;
    std::optional<std::vector<float>> sun_angles;  // elevation, azimuth (degrees)
    std::optional<std::vector<float>> sun_dir;
    std::optional<float> sun_irradiance;
    std::filesystem::path out = "out";
    std::vector<std::string> layers{"final", "ldr", "direct", "indirect", "albedo", "normal"};
    std::string device;
    bool validation = false;
    bool list_devices = false;
    bool print_graph = false;
    std::filesystem::path graph_dot;
    std::filesystem::path screenshot;
    bool frames_given = false;
    bool out_given = false;
    bool layers_given = false;
    bool allow_external_uris = false;
    bool text_panel = false;  // windowed: the text panel instead of the settings window
    Mode mode = Mode::Auto;
    samples::RenderSettings render;
};

Cli make_cli(Options& o) {
    std::string scenes;
    for (const auto& n : eng::scene::builtin_scene_names())
        scenes += (scenes.empty() ? "" : ", ") + n;
    Cli cli(
        "lpv_scenes",
        "Renders a scene with the engine's direct lighting and global illumination and prints the\n"
        "GPU time of every render-graph node per frame and a summary. Headless (images written to\n"
        "--out) unless a display is available or --window is given.");
    cli.section("Scene");
    cli.option("--scene", "NAME|FILE",
               "built-in scene (" + scenes + ") or a .gltf/.glb file [atrium]",
               [&](const std::string& v) { o.scene = v; });
    cli.option("--camera", "PX,PY,PZ,TX,TY,TZ",
               "camera position and the point it looks at (metres)",
               [&](const std::string& v) { o.camera = Cli::to_floats("--camera", v, 6); });
    cli.option("--fov", "DEGREES", "vertical field of view [the scene camera's]",
               [&](const std::string& v) { o.fov_degrees = Cli::to_float("--fov", v, 1, 170); });
    cli.option("--sun", "ELEVATION,AZIMUTH",
               "sun angles in degrees, elevation 0 to 90 (azimuth 0 travels towards -Z)",
               [&](const std::string& v) {
                   o.sun_angles = Cli::to_floats("--sun", v, 2);
                   const float elevation = (*o.sun_angles)[0];
                   if (elevation < 0.0f) {
                       eng::fail(
                           "--sun: elevation {} is not in [0, 90]: below the horizon the sun "
                           "would shine up through the ground",
                           elevation);
                   }
                   if (elevation > 90.0f) {
                       eng::fail(
                           "--sun: elevation {} is not in [0, 90]: 90 is the zenith; for a sun "
                           "past it, give elevation {} and the azimuth turned by 180",
                           elevation, 180.0f - elevation);
                   }
               });
    cli.option("--sun-dir", "X,Y,Z", "sun direction of travel, downwards (Y <= 0; normalised)",
               [&](const std::string& v) {
                   o.sun_dir = Cli::to_floats("--sun-dir", v, 3);
                   if ((*o.sun_dir)[1] > 0.0f) {
                       eng::fail(
                           "--sun-dir {}: the light travels upwards (Y > 0), from a sun below "
                           "the horizon",
                           v);
                   }
               });
    cli.option("--sun-irradiance", "W/M2",
               fmt::format("sun irradiance on a plane facing it, up to {:g} [the scene's]",
                           eng::scene::kMaxIrradiance),
               [&](const std::string& v) {
                   o.sun_irradiance =
                       Cli::to_float("--sun-irradiance", v, 0, eng::scene::kMaxIrradiance);
               });
    cli.flag("--allow-external-uris",
             "let a glTF's buffer and image URIs name files outside its folder",
             [&] { o.allow_external_uris = true; });
    cli.section("Output");
    cli.option("--width", "PIXELS", "render width [1280]", [&](const std::string& v) {
        o.render.width = Cli::to_uint("--width", v, 16, 8192);
    });
    cli.option("--height", "PIXELS", "render height [720]", [&](const std::string& v) {
        o.render.height = Cli::to_uint("--height", v, 16, 8192);
    });
    cli.option("--frames", "N",
               "frames to render headless (timings of each; images of the last) [3]",
               [&](const std::string& v) {
                   o.frames = Cli::to_uint("--frames", v, 1, 100000);
                   o.frames_given = true;
               });
    cli.option("--out", "FOLDER", "where images are written (headless) [out]",
               [&](const std::string& v) {
                   o.out = v;
                   o.out_given = true;
               });
    cli.option(
        "--layers", "LIST",
        "layers written: final, ldr, direct, indirect, albedo, normal, depth, any blackboard "
        "image (lpv.rsm.flux), or none [final,ldr,direct,indirect,albedo,normal]",
        [&](const std::string& v) {
            o.layers = v == "none" ? std::vector<std::string>{} : Cli::to_list("--layers", v);
            o.layers_given = true;
            for (const std::string& layer : o.layers) {
                if (layer == "none") eng::fail("--layers: 'none' cannot be listed with others");
                samples::layer_resource(layer);  // validates
            }
        });
    cli.option("--exposure", "X", "exposure multiplier before the tone curve [1]",
               [&](const std::string& v) {
                   o.render.tonemap.exposure = Cli::to_float("--exposure", v, 0, 1e6f);
               });
    cli.option("--tonemap", "OP", "tone curve: aces, reinhard, clamp [aces]",
               [&](const std::string& v) {
                   if (v == "aces")
                       o.render.tonemap.op = eng::img::ToneMap::Aces;
                   else if (v == "reinhard")
                       o.render.tonemap.op = eng::img::ToneMap::Reinhard;
                   else if (v == "clamp")
                       o.render.tonemap.op = eng::img::ToneMap::Clamp;
                   else
                       eng::fail("--tonemap: '{}' is not one of aces, reinhard, clamp", v);
               });
    cli.option("--print-graph", "on|off", "print the compiled render graph with GPU times [off]",
               [&](const std::string& v) { o.print_graph = Cli::to_bool("--print-graph", v); });
    cli.option("--graph-dot", "FILE", "write the compiled render graph as Graphviz",
               [&](const std::string& v) { o.graph_dot = v; });
    cli.section("Direct lighting");
    cli.option("--shadow-cascades", "N", "shadow cascades [6]", [&](const std::string& v) {
        o.render.shadows.cascades = Cli::to_uint("--shadow-cascades", v, 1, 8);
    });
    cli.option("--shadow-resolution", "TEXELS", "shadow map size per cascade [1024]",
               [&](const std::string& v) {
                   o.render.shadows.resolution = Cli::to_uint("--shadow-resolution", v, 16, 8192);
               });
    cli.option("--shadow-distance", "METRES", "view depth covered by the cascades [scene size]",
               [&](const std::string& v) {
                   o.render.shadows.max_distance =
                       Cli::to_float("--shadow-distance", v, 0.01f, 1e6f);
               });
    cli.option("--pcf-radius", "TEXELS", "shadow filter radius [1]", [&](const std::string& v) {
        o.render.shadows.pcf_radius = Cli::to_float("--pcf-radius", v, 0, 8);
    });
    samples::add_gi_options(cli, o.render);
    cli.section("Device");
    cli.option("--device", "NAME", "use the device whose name contains NAME (also ENGINE_DEVICE)",
               [&](const std::string& v) { o.device = v; });
    cli.flag("--list-devices", "list Vulkan devices and what each lacks, then exit",
             [&] { o.list_devices = true; });
    cli.flag("--validation", "enable the Vulkan validation layers (also ENGINE_VALIDATION=1)",
             [&] { o.validation = true; });
    cli.flag("--headless", "render offscreen even if a display is available",
             [&] { o.mode = Mode::Headless; });
    cli.flag("--window", "open a window (fly camera: WASD/QE + right mouse, sun: arrow keys)",
             [&] { o.mode = Mode::Window; });
    cli.option("--panel", "imgui|text",
               "windowed mode: the settings window (Dear ImGui: every setting, per-node GPU time "
               "graphs) or a text panel of timings and keys [imgui]",
               [&](const std::string& v) {
                   if (v != "imgui" && v != "text") {
                       eng::fail("--panel {}: choose imgui or text", v);
                   }
                   o.text_panel = v == "text";
               });
    cli.option("--screenshot", "FILE.png",
               "windowed mode: save the last presented frame (with --frames, quit after them)",
               [&](const std::string& v) { o.screenshot = v; });
    return cli;
}

void list_devices() {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.apiVersion = VK_API_VERSION_1_3;
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    VkInstance instance = VK_NULL_HANDLE;
    ENG_VK_CHECK(vkCreateInstance(&info, nullptr, &instance));
    for (const auto& r : eng::vk::Context::survey(instance, samples::Renderer::requirements())) {
        std::string missing;
        for (const auto& m : r.missing) missing += (missing.empty() ? "" : ", ") + m;
        fmt::print("{} ({}; {}): {}\n", r.info.name, eng::vk::device_type_name(r.info.type),
                   r.info.driver, missing.empty() ? "usable" : "lacks " + missing);
    }
    vkDestroyInstance(instance, nullptr);
}

struct Frame {
    eng::scene::Camera camera;
    eng::scene::DirectionalLight sun;
};

Frame initial_frame(const Options& o, const eng::scene::Scene& scene) {
    Frame f;
    f.camera =
        scene.cameras.empty() ? eng::scene::default_camera(scene.bounds()) : scene.cameras.front();
    if (o.camera) {
        const auto& c = *o.camera;
        f.camera.position = {c[0], c[1], c[2]};
        const glm::vec3 target{c[3], c[4], c[5]};
        if (glm::length(target - f.camera.position) < 1e-6f)
            eng::fail("--camera: the target equals the position");
        f.camera.forward = glm::normalize(target - f.camera.position);
        const glm::vec3 right = glm::cross(f.camera.forward, glm::vec3(0, 1, 0));
        f.camera.up = glm::length(right) > 1e-4f
                          ? glm::normalize(glm::cross(glm::normalize(right), f.camera.forward))
                          : glm::vec3(0, 0, -1);
    }
    if (o.fov_degrees) f.camera.vertical_fov = glm::radians(*o.fov_degrees);
    f.camera.aspect = 0.0f;  // follow the render size
    f.sun = scene.lights.empty() ? eng::scene::DirectionalLight{} : scene.lights.front();
    if (scene.lights.empty())
        f.sun.direction = eng::scene::sun_direction(glm::radians(60.0f), glm::radians(30.0f));
    if (o.sun_angles) {
        f.sun.direction = eng::scene::sun_direction(glm::radians((*o.sun_angles)[0]),
                                                    glm::radians((*o.sun_angles)[1]));
    }
    if (o.sun_dir) {
        const glm::vec3 d{(*o.sun_dir)[0], (*o.sun_dir)[1], (*o.sun_dir)[2]};
        if (glm::length(d) < 1e-6f) eng::fail("--sun-dir: the direction is zero");
        f.sun.direction = glm::normalize(d);
    }
    if (o.sun_irradiance) f.sun.irradiance = *o.sun_irradiance;
    return f;
}

// The emissive surfaces that light the scene through the GI (lpv/emitters.hpp), and a warning
// where a cascade had too many for points at half its cell.
void print_emitters(const lpv::LpvModule& gi) {
    size_t points = 0;
    for (uint32_t c = 0; c < gi.cascades().size(); ++c) points += gi.emitter_points(c).size();
    if (points == 0) return;
    fmt::print(
        "emitters: {} points over {} cascades, {} in the finest at {:.3g} m, lighting the scene "
        "through the GI\n",
        points, gi.cascades().size(), gi.emitter_points(0).size(), gi.emitter_spacing(0));
    for (uint32_t c = 0; c < gi.cascades().size(); ++c) {
        const float half_cell = 0.5f * gi.cascades()[c].cell_size;
        if (gi.emitter_spacing(c) > half_cell * 1.001f) {
            fmt::print(stderr,
                       "warning: the emissive surfaces need more than {} points at half the cell "
                       "of cascade {} ({:.3g} m); sampled at {:.3g} m, their light may show as "
                       "spots\n",
                       lpv::kMaxEmitterPoints, c, half_cell, gi.emitter_spacing(c));
            break;
        }
    }
}

std::string timing_line(const std::vector<samples::NodeTime>& times) {
    std::string line;
    double total = 0;
    for (const auto& t : times) {
        line += fmt::format(" | {} {:.2f}", t.name, t.ms);
        total += t.ms;
    }
    return fmt::format("{:.2f} ms GPU{}", total, line);
}

int run_headless(const Options& o, eng::scene::Scene& scene) {
    eng::vk::ContextDesc desc;
    desc.app_name = "lpv_scenes";
    desc.validation = o.validation;
    desc.device = o.device;
    desc.requirements = samples::Renderer::requirements();
    eng::vk::Context context(desc);
    fmt::print("device: {} ({}, {})\n", context.info().name,
               eng::vk::device_type_name(context.info().type), context.info().driver);
    fmt::print("scene: {} ({} triangles, {} materials), {}x{}, {} frames\n", scene.name,
               scene.triangle_count(), scene.materials.size(), o.render.width, o.render.height,
               o.frames);
    samples::Renderer renderer(context, scene);
    renderer.settings = o.render;
    const Frame frame = initial_frame(o, scene);
    samples::TimingStats stats;
    uint32_t reused_frames = 0;
    for (uint32_t i = 0; i < o.frames; ++i) {
        const auto start = std::chrono::steady_clock::now();
        renderer.render(frame.camera, frame.sun,
                        i + 1 == o.frames ? o.layers : std::vector<std::string>{});
        const double wall =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        const auto times = renderer.timings();
        double total = 0;
        for (const auto& t : times) {
            stats.add(t.name, t.ms);
            total += t.ms;
        }
        stats.add_frame(total);
        const bool reused = renderer.settings.gi && renderer.lpv().last_frame_reused();
        std::string gi_note = reused ? ", GI volumes reused" : "";
        if (renderer.settings.gi) {
            const auto& built = renderer.lpv().last_frame_built();
            if (!built.empty() && built.size() < renderer.lpv().cascades().size())
                gi_note = fmt::format(", GI cascades {} built, the others reused",
                                      fmt::join(built, ", "));
        }
        fmt::print("frame {}/{}: {} (wall {:.0f} ms){}\n", i + 1, o.frames, timing_line(times),
                   wall, gi_note);
        reused_frames += reused ? 1 : 0;
        if (i == 0 && renderer.settings.gi) print_emitters(renderer.lpv());
    }
    fmt::print("\nsummary over {} frames:\n{}", o.frames, stats.table());
    if (reused_frames > 0) {
        fmt::print(
            "GI volumes reused in {} of {} frames (the sun, the geometry, the settings and "
            "the cascades did not change; --reuse off builds them every frame)\n",
            reused_frames, o.frames);
    }
    if (o.print_graph) fmt::print("\n{}", renderer.dump_text());
    if (!o.graph_dot.empty()) {
        std::FILE* f = std::fopen(o.graph_dot.c_str(), "w");
        if (!f) eng::fail("cannot write {}", o.graph_dot.string());
        std::fputs(renderer.dump_graphviz().c_str(), f);
        std::fclose(f);
        fmt::print("graph: {}\n", o.graph_dot.string());
    }
    if (!o.layers.empty()) {
        fmt::print("\nimages:\n");
        for (const auto& w : samples::write_layers(renderer, o.layers, o.out, scene.name)) {
            fmt::print("  {:<9} {}\n", w.layer, w.path.string());
        }
        fmt::print("layer means (linear RGB):\n");
        for (const auto& layer : o.layers) {
            const eng::img::Mean m = eng::img::mean(renderer.layer(layer));
            fmt::print("  {:<9} {:.4g} {:.4g} {:.4g}\n", layer, m.r, m.g, m.b);
        }
        samples::check_finite_layers(renderer, o.layers);
    }
    if (context.validation_enabled()) {
        fmt::print("validation: {} errors, {} warnings\n", context.validation().errors(),
                   context.validation().warnings());
        if (context.validation().errors() > 0) return 3;
    }
    return 0;
}

// Dear ImGui for the window (--panel imgui): its context and GLFW backend (the window's input),
// the font atlas and each frame's draw data for overlay.ui (samples/ui.hpp).
class Ui {
public:
    Ui(eng::platform::Window& window, bool on) : on_(on) {
        if (!on_) return;
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini beside the app
        ImGui::StyleColorsDark();
        ImGui_ImplGlfw_InitForVulkan(window.glfw_window(), true);
        font = samples::ui_font();
    }
    ~Ui() {
        if (!on_) return;
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
    Ui(const Ui&) = delete;
    Ui& operator=(const Ui&) = delete;

    bool on() const { return on_; }
    bool wants_keyboard() const { return on_ && ImGui::GetIO().WantCaptureKeyboard; }
    bool wants_mouse() const { return on_ && ImGui::GetIO().WantCaptureMouse; }
    void begin() {
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
    }
    void end() {
        ImGui::Render();
        frame = samples::capture_ui(*ImGui::GetDrawData());
    }

    samples::TimingHistory history;
    std::shared_ptr<const samples::UiFrame> frame;
    std::shared_ptr<const samples::UiFont> font;

private:
    bool on_;
};

int run_window(const Options& o, eng::scene::Scene& scene) {
    eng::platform::Window window(
        {"lpv_scenes: " + scene.name, o.render.width, o.render.height, true});
    eng::vk::ContextDesc desc;
    desc.app_name = "lpv_scenes";
    desc.validation = o.validation;
    desc.device = o.device;
    desc.instance_extensions = eng::platform::Window::required_instance_extensions();
    desc.create_surface = [&](VkInstance instance) { return window.create_surface(instance); };
    desc.requirements = samples::Renderer::requirements();
    eng::vk::Context context(desc);
    fmt::print("device: {} ({})\n", context.info().name, context.info().driver);
    samples::Renderer renderer(context, scene);
    renderer.settings = o.render;
    eng::platform::Swapchain swapchain(context, window.framebuffer_size(), 2);
    Frame frame = initial_frame(o, scene);
    eng::scene::FlyCamera fly = eng::scene::FlyCamera::from(frame.camera);
    fly.speed = std::max(glm::length(scene.bounds().size()) * 0.15f, 0.2f);
    float sun_elevation = std::asin(std::clamp(-frame.sun.direction.y, -1.0f, 1.0f));
    float sun_azimuth = std::atan2(frame.sun.direction.x, -frame.sun.direction.z);
    auto last = std::chrono::steady_clock::now();
    uint64_t frames = 0;
    // The settings window: ImGui reads the window's input through its GLFW backend.
    Ui ui(window, !o.text_panel);
    while (!window.should_close() && !(o.frames_given && frames >= o.frames)) {
        window.poll_events();
        const auto now = std::chrono::steady_clock::now();
        const float dt = std::min(std::chrono::duration<float>(now - last).count(), 0.25f);
        last = now;
        if (window.key_pressed(GLFW_KEY_ESCAPE)) window.request_close();
        // What the settings window takes, the scene does not.
        const bool keys = !ui.wants_keyboard(), mouse = !ui.wants_mouse();
        glm::vec3 move{0.0f};
        if (keys) {
            if (window.key_down(GLFW_KEY_W)) move.z += 1;
            if (window.key_down(GLFW_KEY_S)) move.z -= 1;
            if (window.key_down(GLFW_KEY_D)) move.x += 1;
            if (window.key_down(GLFW_KEY_A)) move.x -= 1;
            if (window.key_down(GLFW_KEY_E)) move.y += 1;
            if (window.key_down(GLFW_KEY_Q)) move.y -= 1;
        }
        fly.move(move, dt);
        const glm::vec2 delta = window.take_cursor_delta();
        if (mouse && window.mouse_down(GLFW_MOUSE_BUTTON_RIGHT)) fly.look(delta);
        fly.apply_to(frame.camera);
        if (keys && window.key_down(GLFW_KEY_UP))
            sun_elevation = std::min(sun_elevation + dt * 0.5f, 1.55f);
        if (keys && window.key_down(GLFW_KEY_DOWN))
            sun_elevation = std::max(sun_elevation - dt * 0.5f, 0.05f);
        if (keys && window.key_down(GLFW_KEY_LEFT)) sun_azimuth -= dt * 0.5f;
        if (keys && window.key_down(GLFW_KEY_RIGHT)) sun_azimuth += dt * 0.5f;
        if (ui.on()) {
            // The settings window: built on the CPU here, drawn over the frame by the graph.
            samples::UiControls controls{sun_elevation, sun_azimuth, frame.sun.irradiance};
            ui.history.add(renderer.timings());
            ui.begin();
            samples::settings_window(renderer.settings, controls, ui.history);
            ui.end();
            sun_elevation = std::clamp(controls.sun_elevation, 0.02f, 1.57f);
            sun_azimuth = controls.sun_azimuth;
        }
        frame.sun.direction = eng::scene::sun_direction(sun_elevation, sun_azimuth);
        if (window.minimized()) continue;

        renderer.executor().wait_for_slot();
        auto image =
            swapchain.acquire(renderer.executor().frames_submitted(), window.framebuffer_size());
        if (!image) continue;
        renderer.settings.width = image->extent.width;
        renderer.settings.height = image->extent.height;
        samples::Renderer::Target target;
        target.image = swapchain.import_desc(*image);
        target.sync.wait.push_back({VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO, nullptr,
                                    image->acquired, 0,
                                    VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, 0});
        target.sync.signal.push_back({VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO, nullptr,
                                      image->presented, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT,
                                      0});
        if (ui.on()) {
            target.ui = ui.frame;
            target.ui_font = ui.font;
        } else {
            target.panel.push_back(fmt::format("{}  {}x{}  {}", scene.name, image->extent.width,
                                               image->extent.height, context.info().name));
            double total = 0;
            for (const auto& t : renderer.timings()) {
                target.panel.push_back(fmt::format("{:<28} {:8.2f} ms", t.name, t.ms));
                total += t.ms;
            }
            target.panel.push_back(fmt::format("{:<28} {:8.2f} ms", "GPU total", total));
            target.panel.push_back(fmt::format("sun: elevation {:.0f} deg, azimuth {:.0f} deg",
                                               glm::degrees(sun_elevation),
                                               glm::degrees(sun_azimuth)));
            target.panel.push_back(fmt::format(
                "shadows: {} cascades of {}^2, exposure {:.2f}", renderer.settings.shadows.cascades,
                renderer.settings.shadows.resolution, renderer.settings.tonemap.exposure));
            const lpv::Settings& gi = renderer.settings.lpv;
            target.panel.push_back(
                renderer.settings.gi
                    ? fmt::format("GI: {}, {} cascades of {}^3, {} propagations, RSM {}^2",
                                  lpv::variant_name(gi), gi.cascades, gi.grid, gi.propagations,
                                  gi.rsm_size)
                    : std::string("GI: off"));
            target.panel.push_back(
                fmt::format("    intensity {:.2f}, damping {}, occlusion {}, sky {}, glossy {}, "
                            "translucency {}",
                            gi.intensity, gi.damping ? "on" : "off", gi.occlusion ? "on" : "off",
                            gi.sky_light ? "on" : "off", gi.glossy ? "on" : "off",
                            gi.translucency ? "on" : "off"));
            target.panel.push_back(
                "WASD/QE move, right mouse look, arrows: sun, +/-: exposure, Esc: quit");
            target.panel.push_back(
                "G: GI on/off, V: variant, [ ]: propagations, I/K: GI intensity, B: damping, "
                "O: occlusion, L: sky light, R: glossy, T: translucency");
        }
        if (keys) {
            if (window.key_pressed(GLFW_KEY_EQUAL)) renderer.settings.tonemap.exposure *= 1.25f;
            if (window.key_pressed(GLFW_KEY_MINUS)) renderer.settings.tonemap.exposure /= 1.25f;
            lpv::Settings& change = renderer.settings.lpv;
            if (window.key_pressed(GLFW_KEY_G)) renderer.settings.gi = !renderer.settings.gi;
            if (window.key_pressed(GLFW_KEY_V)) {
                const auto& names = lpv::variant_names();
                const auto it = std::find(names.begin(), names.end(), lpv::variant_name(change));
                lpv::apply_variant(
                    change,
                    names[it == names.end() ? 0 : (size_t(it - names.begin()) + 1) % names.size()]);
            }
            if (window.key_pressed(GLFW_KEY_RIGHT_BRACKET)) {
                change.propagations = std::min(std::max(change.propagations * 2, 1u), 64u);
            }
            if (window.key_pressed(GLFW_KEY_LEFT_BRACKET)) change.propagations /= 2;
            if (window.key_pressed(GLFW_KEY_I)) change.intensity *= 1.25f;
            if (window.key_pressed(GLFW_KEY_K)) change.intensity /= 1.25f;
            if (window.key_pressed(GLFW_KEY_B)) change.damping = !change.damping;
            if (window.key_pressed(GLFW_KEY_O)) change.occlusion = !change.occlusion;
            if (window.key_pressed(GLFW_KEY_L)) change.sky_light = !change.sky_light;
            if (window.key_pressed(GLFW_KEY_R)) change.glossy = !change.glossy;
            if (window.key_pressed(GLFW_KEY_T)) change.translucency = !change.translucency;
        }
        const bool last_frame = o.frames_given && frames + 1 == o.frames;
        const bool shoot = !o.screenshot.empty() && last_frame;
        renderer.render(frame.camera, frame.sun,
                        shoot ? std::vector<std::string>{"ldr"} : std::vector<std::string>{},
                        &target);
        swapchain.present(*image, window.framebuffer_size());
        ++frames;
    }
    renderer.executor().wait_idle();
    fmt::print("{} frames presented, swapchain recreated {} times\n", frames,
               swapchain.recreations());
    for (const auto& t : renderer.timings()) fmt::print("  {:<28} {:8.2f} ms\n", t.name, t.ms);
    if (!o.screenshot.empty()) {
        eng::img::write_png(o.screenshot, renderer.layer("ldr"));
        fmt::print("screenshot: {}\n", o.screenshot.string());
    }
    if (context.validation_enabled()) {
        fmt::print("validation: {} errors, {} warnings\n", context.validation().errors(),
                   context.validation().warnings());
        if (context.validation().errors() > 0) return 3;
    }
    return 0;
}

// Options that one mode ignores are errors in it, and output paths are checked (and created)
// before anything renders.
void check_options(const Options& o, bool window) {
    if (window) {
        if (o.out_given || o.layers_given) {
            eng::fail("--out and --layers are for headless runs; in a window use --screenshot");
        }
        if (o.print_graph || !o.graph_dot.empty()) {
            eng::fail("--print-graph and --graph-dot are for headless runs (add --headless)");
        }
        if (!o.screenshot.empty()) {
            if (!o.frames_given) eng::fail("--screenshot in windowed mode needs --frames");
            samples::prepare_file(o.screenshot, "--screenshot");
        }
        return;
    }
    if (!o.screenshot.empty()) {
        eng::fail(
            "--screenshot saves a presented frame and needs a window (--window, and a display); "
            "headless runs write --layers to --out");
    }
    if (!o.layers.empty()) samples::prepare_folder(o.out, "--out");
    if (!o.graph_dot.empty()) samples::prepare_file(o.graph_dot, "--graph-dot");
}

}  // namespace

int main(int argc, char** argv) {
    try {
        Options o;
        Cli cli = make_cli(o);
        if (!cli.parse(argc, argv)) return 0;
        cli.exclusive("--headless", "--window");
        cli.exclusive("--sun", "--sun-dir");
        if (o.list_devices) {
            list_devices();
            return 0;
        }
        lpv::validate(o.render.lpv);
        if (!o.render.gi) {
            if (o.layers_given && std::ranges::count(o.layers, std::string("indirect")) > 0) {
                eng::fail("--layers indirect: the GI is off (--gi off), so there is none");
            }
            std::erase(o.layers, std::string("indirect"));
        }
        const bool window = o.mode == Mode::Window ||
                            (o.mode == Mode::Auto && eng::platform::Window::display_available());
        check_options(o, window);
        // In a window the sky light can be turned on later (L); headless, the radiance is lost.
        if (!window && cli.given("--sky-radiance") && !o.render.lpv.sky_light) {
            eng::fail(
                "--sky-radiance sets the sky light's radiance, which is off; add --sky-light on");
        }
        eng::scene::LoadOptions load;
        load.allow_external_uris = o.allow_external_uris;
        eng::scene::Scene scene = samples::load_scene(o.scene, load);
        samples::check_cell_size(o.render, scene);
        return window ? run_window(o, scene) : run_headless(o, scene);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lpv_scenes: error: %s\n", e.what());
        return 1;
    }
}
