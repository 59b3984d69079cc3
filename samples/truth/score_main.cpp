// lpv_score: renders the truth kit's scenes with the engine (its defaults, or the GI options
// given) and scores the indirect light against the Cycles truth. See --help and
// tests/truth/README.md.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/image/image_files.hpp"
#include "engine/scene/gltf.hpp"
#include "engine/util/error.hpp"
#include "engine/vk/context.hpp"
#include "samples/cli.hpp"
#include "samples/gi_options.hpp"
#include "samples/output.hpp"
#include "samples/renderer.hpp"
#include "truth/kit.hpp"
#include "truth/score.hpp"

namespace {

namespace fs = std::filesystem;

struct Options {
    fs::path kit = truth::default_kit();
    std::vector<std::string> scenes;  // kit names or folders in the shared layout
    fs::path out = "out/score";
    fs::path json;
    fs::path images;  // score <images>/<scene>.indirect.exr instead of rendering
    std::string device;
    bool validation = false;
    bool cell_sweep = false;
    samples::RenderSettings render;
};

struct Spread {
    double min = 0, median = 0, max = 0;
};

// NaN if any value is (a scene without sunlit pixels) or there is none, so that no range check
// passes on it.
Spread spread(std::vector<double> v) {
    if (v.empty()) return {NAN, NAN, NAN};
    for (const double x : v) {
        if (!std::isfinite(x)) return {NAN, NAN, NAN};
    }
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return {v.front(), n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]), v.back()};
}

std::string spread_text(const Spread& s) {
    return fmt::format("{:.2f}/{:.2f}/{:.2f}", s.min, s.median, s.max);
}

// A kit scene by name, or a folder: the kit's layout (scene.json) or the shared one
// (scene_info.json beside a .gltf, truth/ with its EXRs).
truth::TruthScene load(const Options& o, const std::string& scene) {
    const fs::path folder = fs::path(scene).lexically_normal();
    if (fs::is_directory(folder)) {
        if (fs::is_regular_file(folder / "scene.json")) {
            const fs::path name =
                folder.has_filename() ? folder.filename() : folder.parent_path().filename();
            return truth::load_scene(
                folder.has_filename() ? folder.parent_path() : folder.parent_path().parent_path(),
                name.string());
        }
        if (fs::is_regular_file(folder / "scene_info.json"))
            return truth::load_shared_scene(folder);
        eng::fail(
            "--scenes {}: the folder holds neither a kit scene (scene.json) nor a truth in the "
            "shared layout (scene_info.json)",
            scene);
    }
    if (fs::exists(folder)) {
        eng::fail("--scenes {}: is a file; give a kit scene's name or a truth's folder", scene);
    }
    const std::vector<std::string> names = truth::scene_names(o.kit);
    if (std::find(names.begin(), names.end(), scene) == names.end()) {
        std::string list;
        for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
        eng::fail("--scenes {}: no such scene in the kit {} (it has: {}) and no such folder", scene,
                  o.kit.string(), list.empty() ? "none" : list);
    }
    return truth::load_scene(o.kit, scene);
}

nlohmann::json region_json(const truth::RegionScore& r) {
    return {{"ours", r.ours},
            {"truth", r.truth},
            {"ratio", r.ratio()},
            {"correlation", r.correlation},
            {"pixels", r.pixels}};
}

}  // namespace

int main(int argc, char** argv) {
    try {
        Options o;
        samples::Cli cli("lpv_score",
                         "Renders the truth kit's scenes (tests/truth) with the engine and scores "
                         "the indirect light\nagainst Cycles: energy ratio, per-pixel correlation "
                         "of luminance, sunlit and shadowed\nratios and region means; writes "
                         "truth | ours | difference PNGs.");
        cli.section("Truth");
        cli.option("--kit", "FOLDER", "the truth kit [tests/truth of this source tree]",
                   [&](const std::string& v) { o.kit = v; });
        cli.option("--scenes", "LIST",
                   "kit scene names or folders of truths in the shared layout [every kit scene]",
                   [&](const std::string& v) { o.scenes = samples::Cli::to_list("--scenes", v); });
        cli.option("--out", "FOLDER", "side-by-side images and our EXRs [out/score]",
                   [&](const std::string& v) { o.out = v; });
        cli.option("--json", "FILE", "also write the scores as JSON",
                   [&](const std::string& v) { o.json = v; });
        cli.flag("--cell-sweep",
                 "also score every scene with its finest cell at 0.8-1.25x of its own (10 "
                 "sizes): min/median/max of each score and how many sizes meet the energy goal",
                 [&] { o.cell_sweep = true; });
        cli.option("--images", "FOLDER",
                   "score FOLDER/<scene>.indirect.exr (another build's or renderer's, at the "
                   "truth's size) instead of our indirect light (the scene is still rendered, "
                   "for the direct light's check)",
                   [&](const std::string& v) { o.images = v; });
        samples::add_gi_options(cli, o.render);
        cli.section("Device");
        cli.option("--device", "NAME", "use the device whose name contains NAME",
                   [&](const std::string& v) { o.device = v; });
        cli.flag("--validation", "enable the Vulkan validation layers",
                 [&] { o.validation = true; });
        if (!cli.parse(argc, argv)) return 0;
        if (o.scenes.empty()) o.scenes = truth::scene_names(o.kit);
        if (o.scenes.empty()) eng::fail("the kit {} has no scenes", o.kit.string());
        if (o.cell_sweep && !o.images.empty()) {
            eng::fail("--cell-sweep renders, --images scores what is given; use one");
        }
        // Before any rendering: a run of minutes must not end on an unwritable path.
        samples::prepare_folder(o.out, "--out");
        if (!o.json.empty()) samples::prepare_file(o.json, "--json");
        for (const std::string& name : o.scenes) {
            const truth::TruthScene t = load(o, name);
            const fs::path image = o.images / (t.name + ".indirect.exr");
            if (!o.images.empty() && !fs::is_regular_file(image)) {
                eng::fail("--images {}: there is no {} to score", o.images.string(),
                          image.filename().string());
            }
        }

        eng::vk::ContextDesc desc;
        desc.app_name = "lpv_score";
        desc.validation = o.validation;
        desc.device = o.device;
        desc.requirements = samples::Renderer::requirements();
        eng::vk::Context context(desc);
        fmt::print("device: {}\n", context.info().name);
        fmt::print("{:<12} {:>7} {:>7} {:>7} {:>7} {:>8}\n", "scene", "energy", "corr", "sunlit",
                   "shadow", "direct");
        nlohmann::json all = nlohmann::json::object();
        for (const std::string& name : o.scenes) {
            truth::TruthScene t = load(o, name);
            // More bounces are scored against the truth of as many, where the kit has it.
            if (o.render.lpv.bounces == 2) {
                if (t.indirect2.pixels.empty()) {
                    fmt::print(
                        "{:<12} skipped: no two-bounce truth (indirect2.exr: "
                        "make_truth.py --two-bounces)\n",
                        t.name);
                    continue;
                }
                t.indirect = t.indirect2;
            } else if (o.render.lpv.bounces > 2) {
                eng::fail("--bounces {}: the kit has truths of one and two bounces only",
                          o.render.lpv.bounces);
            }
            const eng::scene::Scene scene = eng::scene::load_gltf(t.gltf);
            if (scene.cameras.empty() || scene.lights.empty()) {
                eng::fail("{} needs a camera and a sun", t.gltf.string());
            }
            samples::check_cell_size(o.render, scene);
            samples::Renderer renderer(context, scene);
            renderer.settings = o.render;
            renderer.settings.width = t.width();
            renderer.settings.height = t.height();
            if (t.sky) {  // scored against the sky's direct light (truth/kit.hpp)
                renderer.settings.lpv.sky_light = true;
                renderer.settings.sky_radiance = *t.sky;
            }
            if (t.glossy) renderer.settings.lpv.glossy = true;  // metals: scored with reflections
            renderer.render(scene.cameras[0], scene.lights[0], {"indirect", "direct"});
            samples::check_finite_layers(renderer, {"indirect", "direct"});
            const eng::img::Image ours =
                o.images.empty() ? renderer.layer("indirect")
                                 : eng::img::read_exr(o.images / (t.name + ".indirect.exr"));
            const truth::Score s = truth::score(ours, t);
            if (s.nonfinite > 0) {  // --images: another renderer's
                eng::fail("{}: {} pixels of {} are NaN or infinite; nothing to score", t.name,
                          s.nonfinite, (o.images / (t.name + ".indirect.exr")).string());
            }
            // The direct light is scored too: it tells whether our frame lines up with the
            // truth's at all (camera, units), before anything is read into the indirect numbers.
            const truth::Score d = truth::score(renderer.layer("direct"), [&] {
                truth::TruthScene direct = t;
                direct.indirect = t.direct;
                return direct;
            }());
            fmt::print("{:<12} {:>7.3f} {:>7.3f} {:>7.3f} {:>7.3f} {:>8.3f}\n", t.name, s.energy,
                       s.correlation, s.sunlit.ratio(), s.shadowed.ratio(), d.energy);
            for (const auto& [region, r] : s.regions) {
                fmt::print(
                    "    {:<16} ours {:10.5f}  truth {:10.5f}  ratio {:7.3f}  corr {:6.3f}  ({} "
                    "px)\n",
                    region, r.ours, r.truth, r.ratio(), r.correlation, r.pixels);
            }
            fs::create_directories(o.out);
            truth::write_side_by_side(o.out / (t.name + ".png"), ours, t);
            eng::img::write_exr(o.out / (t.name + ".indirect.exr"), ours);
            nlohmann::json j = {{"energy", s.energy},
                                {"correlation", s.correlation},
                                {"sunlit", region_json(s.sunlit)},
                                {"shadowed", region_json(s.shadowed)},
                                {"direct_energy", d.energy},
                                {"nonfinite", s.nonfinite},
                                {"surface_pixels", s.surface_pixels}};
            for (const auto& [region, r] : s.regions) j["regions"][region] = region_json(r);
            if (o.cell_sweep) {
                const float cell = renderer.lpv().cascades().at(0).cell_size;
                std::vector<double> factors, energy, correlation, sunlit, shadowed;
                int in_band = 0;
                // truth::kCellSweep times the scene's finest cell (the default's, or the one
                // given).
                const glm::vec3 size = scene.bounds().size();
                const float across = std::max({size.x, size.y, size.z});
                for (const float f : truth::kCellSweep) {
                    // Under 2 cells across the LPV moves no light (samples::check_cell_size).
                    if (2.0f * f * cell > across) {
                        fmt::print("    cells of {:.4g} m skipped: under 2 across the scene\n",
                                   f * cell);
                        continue;
                    }
                    factors.push_back(std::round(100.0 * f) / 100.0);
                    renderer.settings.lpv.cell_size = f * cell;
                    renderer.render(scene.cameras[0], scene.lights[0], {"indirect"});
                    samples::check_finite_layers(renderer, {"indirect"});
                    const truth::Score k = truth::score(renderer.layer("indirect"), t);
                    energy.push_back(k.energy);
                    correlation.push_back(k.correlation);
                    sunlit.push_back(k.sunlit.ratio());
                    shadowed.push_back(k.shadowed.ratio());
                    in_band += k.energy >= 0.8 && k.energy <= 1.25;
                }
                renderer.settings.lpv.cell_size = o.render.lpv.cell_size;
                const Spread e = spread(energy), c = spread(correlation), su = spread(sunlit),
                             sh = spread(shadowed);
                fmt::print(
                    "    cells 0.8-1.25x of {:.4g} m (min/median/max): energy {}, corr {}, sunlit "
                    "{}, shadow {}; energy within 0.8-1.25 at {} of {} sizes\n",
                    cell, spread_text(e), spread_text(c), spread_text(su), spread_text(sh), in_band,
                    energy.size());
                const auto spread_json = [](const Spread& x) {
                    return nlohmann::json{{"min", x.min}, {"median", x.median}, {"max", x.max}};
                };
                j["cell_sweep"] = {{"cell", cell},
                                   {"factors", factors},
                                   {"energy", energy},
                                   {"correlation", correlation},
                                   {"sunlit", sunlit},
                                   {"shadowed", shadowed},
                                   {"energy_spread", spread_json(e)},
                                   {"correlation_spread", spread_json(c)},
                                   {"energy_in_band", in_band}};
            }
            all[t.name] = j;
        }
        if (all.empty()) eng::fail("no scene was scored");
        fmt::print("images: {}\n", o.out.string());
        if (!o.json.empty()) {
            std::ofstream f(o.json);
            if (!f) eng::fail("--json {}: cannot be written", o.json.string());
            f << all.dump(2) << "\n";
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lpv_score: error: %s\n", e.what());
        return 1;
    }
}
