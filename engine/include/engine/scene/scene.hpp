#pragma once
// A scene ready to render: world-space triangles (node transforms already applied), materials,
// textures, directional lights and an optional camera. Made by the glTF loader (gltf.hpp) or in
// code (builtin.hpp).
//
// Units and conventions: metres; Y up (glTF axes); right-handed; a directional light's
// `direction` is the direction the light travels (from the sun towards the scene), and its
// `irradiance` is in W/m^2 on a plane facing it (glTF's lux divided by 683, the exporter's
// photometric convention). A white Lambert surface facing such a light has radiance
// irradiance / pi.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/util/glm.hpp"

namespace eng::scene {

struct Vertex {
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f, 1.0f, 0.0f};
    glm::vec2 uv{0.0f};
};

struct Texture {
    std::string name;
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<uint8_t> rgba8;  // width * height * 4, row 0 at the top
    bool srgb = true;            // base-colour textures are sRGB-encoded
};

struct Material {
    std::string name;
    glm::vec4 base_color{1.0f};       // linear RGBA factor
    int32_t base_color_texture = -1;  // index into Scene::textures, or -1
    float metallic = 0.0f;
    float roughness = 1.0f;
    // Emitted radiance, W/(m^2 sr) per channel, times the emissive texture's colour where it
    // has one (an index into Scene::textures, sRGB-encoded; -1: none).
    glm::vec3 emissive{0.0f};
    int32_t emissive_texture = -1;
    // Diffuse transmission (KHR_materials_diffuse_transmission): the share of the diffuse light
    // that passes through (a thin sheet: cloth, paper), tinted by transmission_color; the rest,
    // 1 - transmission, is reflected with the base colour.
    float transmission = 0.0f;
    glm::vec3 transmission_color{1.0f};
};

// One draw: a range of Scene::indices with one material.
struct Draw {
    uint32_t first_index = 0;
    uint32_t index_count = 0;
    uint32_t material = 0;
    uint32_t mesh = 0;  // index into Scene::meshes (the glTF mesh it came from)
};

struct MeshInfo {
    std::string name;
    uint32_t primitives = 0;
};

// The most irradiance a light may carry, W/m^2 (100 suns). The frame's HDR targets are 16-bit
// floats (largest 65504): a white surface facing 1e5 W/m^2 has radiance 1e5 / pi = 3.2e4, so
// this keeps a lit frame finite with room for specular highlights. Loaders and hosts check it.
inline constexpr float kMaxIrradiance = 1.0e5f;
// The most emitted radiance a material may have, W/(m^2 sr): a 16-bit float's largest value.
inline constexpr float kMaxEmission = 65504.0f;
// The smallest scene a loader accepts, metres across its largest side. Smaller ones render
// wrong without a word: the default camera stands at least 1 cm from the centre (a 2 mm scene
// filled 3 % of the view), and the automatic LPV cell is at least 1/8 mm (a scene of 0.2 mm
// spanned under 2 cells: no indirect light).
inline constexpr float kMinSceneExtent = 1.0e-2f;

struct DirectionalLight {
    std::string name;
    glm::vec3 direction{0.0f, -1.0f, 0.0f};  // unit, direction of travel
    glm::vec3 color{1.0f};                   // linear, max component 1 by convention
    float irradiance = 3.14159265f;          // W/m^2
};

// What is wrong with `light` for a renderer, or nothing: a direction that is not a finite
// non-zero vector, a colour x irradiance that is negative, not finite or above `max_irradiance`.
std::optional<std::string> light_problem(const DirectionalLight& light,
                                         float max_irradiance = kMaxIrradiance);

struct Camera {
    std::string name;
    glm::vec3 position{0.0f};
    glm::vec3 forward{0.0f, 0.0f, -1.0f};  // unit
    glm::vec3 up{0.0f, 1.0f, 0.0f};        // unit, orthogonal to forward
    float vertical_fov = 0.8f;             // radians
    float aspect = 0.0f;                   // 0: use the render target's
    float znear = 0.05f;
    float zfar = 100.0f;
};

struct Bounds {
    glm::vec3 min{0.0f};
    glm::vec3 max{0.0f};
    glm::vec3 center() const { return (min + max) * 0.5f; }
    glm::vec3 size() const { return max - min; }
};

struct Scene {
    std::string name;
    std::filesystem::path source;  // empty for built-in scenes
    std::vector<Vertex> vertices;
    std::vector<uint32_t> indices;
    std::vector<Draw> draws;
    std::vector<MeshInfo> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<DirectionalLight> lights;
    std::vector<Camera> cameras;  // the first is the scene's camera
    uint32_t node_count = 0;
    // Things the loader skipped or replaced without failing (a point light, a missing texture
    // image), one sentence each, for the caller to log.
    std::vector<std::string> warnings;

    Bounds bounds() const;
    size_t triangle_count() const { return indices.size() / 3; }
};

}  // namespace eng::scene
