#pragma once
// Emissive surfaces as light sources of the GI. An emissive triangle is sampled into points
// (lpv::Vpl), for each cascade at half its cell, that the injection adds to its volume beside the
// RSM's VPLs: a Lambertian emitter of radiance L and area A has the intensity L A cos(theta)
// along its normal, which is a VPL's sh_cos(n) F / pi with F = pi L A. The propagation, the
// resolve's emitter mask (so that an emitter does not light itself), the later bounces and the fog
// then treat its light as they treat the sun's first bounce: it arrives as indirect light, as
// coarse as the cells, with no shadows finer than the geometry volume. The direct module draws the
// emission itself.
#include <cstdint>
#include <span>
#include <vector>

#include "engine/scene/scene.hpp"
#include "engine/util/glm.hpp"
#include "lpv/cpu_reference.hpp"

namespace lpv {

// One emitting triangle in world space. It emits from the side its normal points to (unit, or
// zero: the side from which p[0], p[1], p[2] run counter-clockwise) with `radiance` W/(m^2 sr)
// per channel, at most eng::scene::kMaxEmission.
struct EmissiveTriangle {
    glm::vec3 p[3]{};
    glm::vec3 normal{0.0f};
    glm::vec3 radiance{0.0f};
    // Optional: the radiance times this texture's colour (sRGB-decoded where Texture::srgb,
    // bilinear, repeating, glTF's uv convention) at each point's uv, interpolated from uv[0..2],
    // as the G-buffer's emission samples it. Read only while sample_emitters runs.
    const eng::scene::Texture* texture = nullptr;
    glm::vec2 uv[3]{};
};

// What a frame's emitters are (FrameInputs::emitters). `version` changes whenever the
// triangles do: the module keeps the sampled points and the built volumes (Settings::reuse) only
// while it stays the same; 0: unknown, sampled again and the volumes rebuilt every frame.
struct Emitters {
    std::vector<EmissiveTriangle> triangles;
    uint64_t version = 0;
};

// The most points the emitters are sampled into for one cascade (at half its cell): 48 bytes
// each in their buffer (3 MiB) and one thread or point each in the injection. Emitters that
// would need more are sampled more coarsely (sample_emitters).
inline constexpr size_t kMaxEmitterPoints = size_t(1) << 16;

// The triangles of every draw of `scene` whose material is emissive (Material::emissive, with its
// emissive texture), each emitting from the side its vertices' normals face (the sum of the
// three; the winding's normal where they cancel). Triangles of no area are left out. They point
// into the scene's textures.
std::vector<EmissiveTriangle> scene_emitters(const eng::scene::Scene& scene);

// The points sample_emitters makes.
struct EmitterPoints {
    std::vector<Vpl> points;
    float spacing = 0.0f;  // the spacing used (larger than asked where max_points was reached)
    glm::vec3 peak_radiance{0.0f};  // per channel, over every emitting triangle
};

// Splits every triangle into k^2 equal triangles, k the fewest with edges at most `spacing`
// long, and makes one point at the centroid of each: flux pi L A / k^2 (times the texture's
// colour there; a black texel makes no point), the triangle's normal. Without a texture the
// points' flux sums to pi L A per triangle exactly (to rounding). Where the points would be
// more than `max_points`, the spacing grows until they fit. Throws eng::Error naming the
// triangle for a position, normal, uv or radiance that is not finite, a negative radiance or one
// above eng::scene::kMaxEmission, or a texture whose pixels are not width x height x 4 bytes, and
// for a spacing that is not positive. Triangles of no area or no
// radiance make no points.
EmitterPoints sample_emitters(std::span<const EmissiveTriangle> triangles, float spacing,
                              size_t max_points = kMaxEmitterPoints);

}  // namespace lpv
