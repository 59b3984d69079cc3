#include "truth/kit.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "engine/image/image_files.hpp"
#include "engine/util/error.hpp"

namespace truth {

namespace fs = std::filesystem;

namespace {

constexpr const char* kRegenerate =
    "regenerate it with: blender -b --factory-startup -P tests/truth/make_truth.py (see "
    "tests/truth/README.md)";

eng::img::Image read(const fs::path& folder, const char* file) {
    const fs::path p = folder / file;
    if (!fs::is_regular_file(p)) eng::fail("truth kit: {} is missing; {}", p.string(), kRegenerate);
    return eng::img::read_exr(p);
}

// A truth's images must be of one size: the scorer walks them pixel by pixel together.
void check_sizes(const TruthScene& s, const char* fix) {
    for (const eng::img::Image* im : {&s.direct, &s.albedo, &s.normal, &s.index}) {
        if (im->width != s.indirect.width || im->height != s.indirect.height) {
            eng::fail("truth: the images of {} differ in size ({}x{} vs {}x{}); {}",
                      s.folder.string(), im->width, im->height, s.indirect.width, s.indirect.height,
                      fix);
        }
    }
}

// <folder>/sun_turns.json (make_truth.py --sun-turns): equally long lists of turns and of
// finite, positive means.
std::vector<SunTurn> read_sun_turns(const fs::path& folder) {
    const fs::path path = folder / "sun_turns.json";
    std::ifstream in(path);
    if (!in) eng::fail("truth kit: {} cannot be read", path.string());
    std::vector<SunTurn> turns;
    try {
        const nlohmann::json j = nlohmann::json::parse(in);
        const auto degrees = j.at("turns_deg").get<std::vector<float>>();
        const auto means = j.at("indirect_mean").get<std::vector<double>>();
        if (degrees.size() != means.size() || degrees.empty()) {
            eng::fail("truth kit: {}: {} turns but {} means", path.string(), degrees.size(),
                      means.size());
        }
        for (size_t i = 0; i < degrees.size(); ++i) {
            if (!std::isfinite(degrees[i]) || !(means[i] > 0.0) || !std::isfinite(means[i])) {
                eng::fail("truth kit: {}: turn {} ({} degrees) has mean {}, not a positive number",
                          path.string(), i, degrees[i], means[i]);
            }
            turns.push_back({degrees[i], means[i]});
        }
    } catch (const nlohmann::json::exception& e) {
        eng::fail(
            "truth kit: {} is not a list of sun turns: {}; regenerate it with make_truth.py "
            "--sun-turns (tests/truth/README.md)",
            path.string(), e.what());
    }
    return turns;
}

}  // namespace

fs::path default_kit() {
    if (const char* env = std::getenv("LPV_TRUTH_KIT"); env && *env) return env;
    return LPV_TRUTH_KIT_DIR;
}

std::vector<std::string> scene_names(const fs::path& kit) {
    if (!fs::is_directory(kit)) {
        eng::fail("truth kit: folder {} does not exist; pass --kit or set LPV_TRUTH_KIT",
                  kit.string());
    }
    std::vector<std::string> out;
    for (const auto& entry : fs::directory_iterator(kit)) {
        if (entry.is_directory() && fs::is_regular_file(entry.path() / "scene.json")) {
            out.push_back(entry.path().filename().string());
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::vector<int> TruthScene::region_ids(const std::string& region) const {
    if (auto it = regions.find(region); it != regions.end()) return {it->second};
    if (auto it = groups.find(region); it != groups.end()) {
        std::vector<int> ids;
        for (const auto& r : it->second) {
            const auto found = regions.find(r);
            if (found == regions.end()) {
                eng::fail("truth kit: group '{}' of scene '{}' names unknown region '{}'", region,
                          name, r);
            }
            ids.push_back(found->second);
        }
        return ids;
    }
    std::string known;
    for (const auto& [r, id] : regions) known += (known.empty() ? "" : ", ") + r;
    for (const auto& [g, list] : groups) known += ", " + g;
    eng::fail("truth kit: scene '{}' has no region or group '{}'; it has: {}", name, region, known);
}

TruthScene load_scene(const fs::path& kit, const std::string& name) {
    TruthScene s;
    s.name = name;
    s.folder = kit / name;
    const fs::path info_path = s.folder / "scene.json";
    std::ifstream in(info_path);
    if (!in) eng::fail("truth kit: {} is missing; {}", info_path.string(), kRegenerate);
    nlohmann::json info;
    // The field being read, for the error: nlohmann's own message names no field.
    std::string field = "the file";
    const auto at = [&](const std::string& pointer) -> const nlohmann::json& {
        field = pointer;
        return info.at(nlohmann::json::json_pointer(pointer));
    };
    try {
        info = nlohmann::json::parse(in);
        if (!at("/regions").is_object())
            eng::fail("truth kit: {}: /regions is not an object", info_path.string());
        for (const auto& [region, id] : at("/regions").items()) {
            field = "/regions/" + region;
            // index.exr's values: whole numbers from 1 (0 is "no surface"), one per region.
            if (!id.is_number_integer() || id.get<int>() < 1) {
                eng::fail("truth kit: {}: {} is {}, not a whole number of at least 1",
                          info_path.string(), field, id.dump());
            }
            for (const auto& [other, other_id] : s.regions) {
                if (other_id == id.get<int>()) {
                    eng::fail("truth kit: {}: regions '{}' and '{}' share the index {}",
                              info_path.string(), other, region, other_id);
                }
            }
            s.regions[region] = id.get<int>();
        }
        for (const auto& [group, list] : at("/groups").items()) {
            field = "/groups/" + group;
            s.groups[group] = list.get<std::vector<std::string>>();
        }
        s.sun_irradiance = at("/sun/irradiance_W_per_m2").get<float>();
        // 0: a truth lit by the sky alone (courtyard_sky).
        if (!(s.sun_irradiance >= 0.0f) || !std::isfinite(s.sun_irradiance)) {
            eng::fail("truth kit: {}: /sun/irradiance_W_per_m2 is {}, not a number of at least 0",
                      info_path.string(), s.sun_irradiance);
        }
        if (info.contains("sky") && !info.at("sky").is_null()) {
            const auto c = at("/sky/radiance_W_per_m2_sr").get<std::vector<float>>();
            if (c.size() != 3)
                eng::fail("truth kit: {}: sky radiance needs 3 channels", info_path.string());
            s.sky = glm::vec3(c[0], c[1], c[2]);
        }
        field = "/emitters";
        s.emitters = info.contains("emitters") && !info.at("emitters").is_null();
        if (s.emitters && s.sky) {
            eng::fail(
                "truth kit: {}: a scene lit by a sky and emitters has no truth to score "
                "either against; give one",
                info_path.string());
        }
        field = "/glossy";
        s.glossy = info.value("glossy", false);
        const std::string gltf = at("/files/gltf").get<std::string>();
        if (gltf.empty()) eng::fail("truth kit: {}: /files/gltf is empty", info_path.string());
        s.gltf = s.folder / gltf;
    } catch (const nlohmann::json::exception& e) {
        eng::fail("truth kit: {} is not a valid scene description: at {}, {}; {}",
                  info_path.string(), field, e.what(), kRegenerate);
    }
    if (!fs::is_regular_file(s.gltf)) {
        eng::fail("truth kit: {} is missing; {}", s.gltf.string(), kRegenerate);
    }
    s.direct = read(s.folder, "direct.exr");
    s.indirect = read(s.folder, "indirect.exr");
    s.albedo = read(s.folder, "albedo.exr");
    s.normal = read(s.folder, "normal.exr");
    s.index = read(s.folder, "index.exr");
    if (fs::is_regular_file(s.folder / "indirect2.exr"))
        s.indirect2 = read(s.folder, "indirect2.exr");
    if (s.sky || s.emitters) {
        s.bounce = std::move(s.indirect);
        s.indirect = s.direct;
    }
    check_sizes(s, kRegenerate);
    if (fs::is_regular_file(s.folder / "sun_turns.json")) s.sun_turns = read_sun_turns(s.folder);
    return s;
}

TruthScene load_shared_scene(const fs::path& folder) {
    TruthScene s;
    s.name = folder.filename().string();
    s.folder = folder;
    if (!fs::is_directory(folder)) eng::fail("truth: folder {} does not exist", folder.string());
    for (const auto& entry : fs::directory_iterator(folder)) {
        if (entry.path().extension() != ".gltf") continue;
        if (!s.gltf.empty()) {
            eng::fail("truth: {} holds two .gltf files ({} and {}); a truth is of one scene",
                      folder.string(), s.gltf.filename().string(),
                      entry.path().filename().string());
        }
        s.gltf = entry.path();
    }
    if (s.gltf.empty()) eng::fail("truth: {} holds no .gltf file", folder.string());
    const fs::path info_path = folder / "scene_info.json";
    std::ifstream in(info_path);
    if (!in) eng::fail("truth: {} is missing", info_path.string());
    try {
        s.sun_irradiance = nlohmann::json::parse(in).at("sun").at("strength_W_per_m2").get<float>();
    } catch (const nlohmann::json::exception& e) {
        eng::fail("truth: {} has no sun.strength_W_per_m2 ({})", info_path.string(), e.what());
    }
    const fs::path t = folder / "truth";
    s.direct = eng::img::read_exr(t / "direct.exr");
    s.indirect = eng::img::read_exr(t / "indirect.exr");
    s.albedo = eng::img::read_exr(t / "albedo.exr");
    s.normal = eng::img::read_exr(t / "normal.exr");
    s.index = eng::img::Image(s.normal.width, s.normal.height);
    for (size_t i = 0; i < s.index.pixels.size() / 4; ++i) {
        const float* n = &s.normal.pixels[i * 4];
        s.index.pixels[i * 4] = n[0] * n[0] + n[1] * n[1] + n[2] * n[2] > 0.25f ? 1.0f : 0.0f;
    }
    s.regions["surface"] = 1;
    check_sizes(s, "render them again at one size");
    return s;
}

}  // namespace truth
