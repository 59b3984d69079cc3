#pragma once
// The truth kit (tests/truth/): scenes exported from Blender as glTF, each with Cycles renders of
// its direct light and of exactly one diffuse bounce, and a region index per pixel. This loads
// one scene's files; score.hpp compares our images against them.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/image/image.hpp"
#include "engine/util/glm.hpp"

namespace truth {

struct SunTurn {
    float degrees = 0.0f;
    double indirect_mean = 0.0;  // W/(m^2 sr), luminance
};

struct TruthScene {
    std::string name;
    std::filesystem::path folder;
    std::filesystem::path gltf;
    eng::img::Image direct;    // direct sunlight only (linear radiance)
    eng::img::Image indirect;  // exactly one diffuse bounce, direct excluded
    eng::img::Image albedo;
    eng::img::Image normal;              // world normal, glTF axes
    eng::img::Image index;               // region index in red; 0 where no surface
    std::map<std::string, int> regions;  // name -> index
    std::map<std::string, std::vector<std::string>> groups;  // name -> region names
    float sun_irradiance = 0.0f;                             // W/m^2
    // A scene lit by a uniform sky alone (scene.json "sky"): the sky's radiance, W/(m^2 sr).
    // Our indirect layer then holds the sky light (Settings::sky_light), which is scored against
    // the sky's direct light: for such a scene `indirect` holds direct.exr, and `bounce` the
    // sky light's one diffuse bounce (indirect.exr), which the sky light does not model.
    std::optional<glm::vec3> sky;
    // A scene lit by its emissive surfaces alone (scene.json "emitters"): our indirect layer
    // then holds their light (lpv/emitters.hpp), scored against their direct light, as the sky's
    // is (`indirect` holds direct.exr, `bounce` indirect.exr).
    bool emitters = false;
    eng::img::Image bounce;
    // A scene with metals (scene.json "glossy"): `indirect` holds their glossy reflections too,
    // so our indirect layer is rendered with Settings::glossy on.
    bool glossy = false;
    // Exactly two diffuse bounces (indirect2.exr, make_truth.py --two-bounces), where the kit has
    // them: the second bounce is indirect2 - indirect. Empty elsewhere.
    eng::img::Image indirect2;
    // The mean indirect luminance over all pixels with the sun turned about +Y by each turn
    // (sun_turns.json, make_truth.py --sun-turns), where the kit has it: the truth of the
    // sun-step test. Empty elsewhere.
    std::vector<SunTurn> sun_turns;

    uint32_t width() const { return indirect.width; }
    uint32_t height() const { return indirect.height; }
    // Region indices of a region or group name (throws eng::Error naming the known ones).
    std::vector<int> region_ids(const std::string& name) const;
};

// The kit's folder in this source tree (tests/truth), unless LPV_TRUTH_KIT names another.
std::filesystem::path default_kit();
// The scene folders of a kit (those with a scene.json), sorted by name.
std::vector<std::string> scene_names(const std::filesystem::path& kit);
// Loads kit/<name>: scene.json, the glTF path and the EXRs. A missing or inconsistent file is an
// eng::Error naming it and how to regenerate the kit.
TruthScene load_scene(const std::filesystem::path& kit, const std::string& name);
// A truth in the layout of ../shared/scenes/blender-cornell-sun: <folder>/*.gltf,
// scene_info.json and truth/{direct,indirect,albedo,normal}.exr. Its surface pixels are those
// with a normal (one region, "surface").
TruthScene load_shared_scene(const std::filesystem::path& folder);

}  // namespace truth
