#include "lpv/emitters.hpp"

#include <algorithm>
#include <cmath>

#include "engine/util/error.hpp"

namespace lpv {

namespace {

constexpr float kPi = 3.14159265358979f;

bool finite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Subdivisions per edge so that every edge of the k^2 triangles is at most `spacing` long.
size_t subdivisions(const EmissiveTriangle& t, float spacing) {
    const float edge = std::max(
        {glm::length(t.p[1] - t.p[0]), glm::length(t.p[2] - t.p[1]), glm::length(t.p[0] - t.p[2])});
    return std::max<size_t>(1, size_t(std::ceil(double(edge) / double(spacing))));
}

float srgb_to_linear(uint8_t v) {
    const float c = float(v) / 255.0f;
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

// The texture's colour at uv: bilinear between texel centres, repeating (the G-buffer's
// sampler).
glm::vec3 texture_colour(const eng::scene::Texture& t, glm::vec2 uv) {
    const glm::vec2 x = uv * glm::vec2(float(t.width), float(t.height)) - 0.5f;
    const glm::vec2 base = glm::floor(x), f = x - base;
    const auto texel = [&](int i, int j) {
        const int w = int(t.width), h = int(t.height);
        const size_t at = 4 * (size_t(((j % h) + h) % h) * t.width + size_t(((i % w) + w) % w));
        glm::vec3 c;
        for (int k = 0; k < 3; ++k) {
            c[k] = t.srgb ? srgb_to_linear(t.rgba8[at + size_t(k)])
                          : float(t.rgba8[at + size_t(k)]) / 255.0f;
        }
        return c;
    };
    // Whole texel coordinates far past the texture are reduced first (floats to int).
    const int i = int(std::fmod(double(base.x), double(t.width)));
    const int j = int(std::fmod(double(base.y), double(t.height)));
    return glm::mix(glm::mix(texel(i, j), texel(i + 1, j), f.x),
                    glm::mix(texel(i, j + 1), texel(i + 1, j + 1), f.x), f.y);
}

}  // namespace

std::vector<EmissiveTriangle> scene_emitters(const eng::scene::Scene& scene) {
    std::vector<EmissiveTriangle> out;
    for (const eng::scene::Draw& d : scene.draws) {
        const eng::scene::Material& material = scene.materials.at(d.material);
        const glm::vec3 radiance = material.emissive;
        if (radiance == glm::vec3(0.0f)) continue;
        const eng::scene::Texture* texture =
            material.emissive_texture >= 0 ? &scene.textures.at(size_t(material.emissive_texture))
                                           : nullptr;
        for (uint32_t i = d.first_index; i + 2 < d.first_index + d.index_count; i += 3) {
            EmissiveTriangle t;
            glm::vec3 shading(0.0f);
            for (int k = 0; k < 3; ++k) {
                const eng::scene::Vertex& v = scene.vertices.at(scene.indices.at(i + k));
                t.p[k] = v.position;
                t.uv[k] = v.uv;
                shading += v.normal;
            }
            const glm::vec3 winding = glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
            const float area2 = glm::length(winding);
            if (!(area2 > 0.0f)) continue;
            t.normal = winding / area2;
            // The side the author's normals face (a quad wound either way emits where it shows).
            if (glm::dot(t.normal, shading) < 0.0f) t.normal = -t.normal;
            t.radiance = radiance;
            t.texture = texture;
            out.push_back(t);
        }
    }
    return out;
}

EmitterPoints sample_emitters(std::span<const EmissiveTriangle> triangles, float spacing,
                              size_t max_points) {
    if (!(spacing > 0.0f) || !std::isfinite(spacing)) {
        eng::fail("LPV emitters: the sampling spacing {} is not a positive length", spacing);
    }
    if (max_points == 0) eng::fail("LPV emitters: max_points must be at least 1");
    EmitterPoints out;
    std::vector<size_t> emitting;  // the triangles that make points
    for (size_t i = 0; i < triangles.size(); ++i) {
        const EmissiveTriangle& t = triangles[i];
        if (!finite(t.p[0]) || !finite(t.p[1]) || !finite(t.p[2]) || !finite(t.normal) ||
            !finite(glm::vec3(t.uv[0], t.uv[1].x)) || !finite(glm::vec3(t.uv[1].y, t.uv[2]))) {
            eng::fail("LPV emitters: triangle {} has a position, normal or uv that is not finite",
                      i);
        }
        if (t.texture &&
            (t.texture->width == 0 || t.texture->height == 0 ||
             t.texture->rgba8.size() != size_t(t.texture->width) * t.texture->height * 4)) {
            eng::fail(
                "LPV emitters: triangle {}'s texture '{}' has {} bytes for {} x {} RGBA8 pixels", i,
                t.texture->name, t.texture->rgba8.size(), t.texture->width, t.texture->height);
        }
        const glm::vec3 l = t.radiance;
        if (!finite(l) || std::min({l.r, l.g, l.b}) < 0.0f ||
            std::max({l.r, l.g, l.b}) > eng::scene::kMaxEmission) {
            eng::fail(
                "LPV emitters: triangle {} has the radiance ({}, {}, {}) W/(m^2 sr); it must be "
                "finite, not negative and at most {} (eng::scene::kMaxEmission)",
                i, l.r, l.g, l.b, eng::scene::kMaxEmission);
        }
        if (l == glm::vec3(0.0f)) continue;
        if (!(glm::length(glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0])) > 0.0f)) continue;
        emitting.push_back(i);
        out.peak_radiance = glm::max(out.peak_radiance, l);
    }
    // The spacing grows by the square root of the excess (the count goes as 1/spacing^2) until
    // the points fit; each round at least 1 % more, so that the rounding up of k ends it.
    for (;;) {
        size_t count = 0;
        for (const size_t i : emitting)
            count += subdivisions(triangles[i], spacing) * subdivisions(triangles[i], spacing);
        if (count <= max_points) break;
        spacing *= std::max(1.01f, std::sqrt(float(count) / float(max_points)));
    }
    out.spacing = spacing;
    for (const size_t i : emitting) {
        const EmissiveTriangle& t = triangles[i];
        const glm::vec3 winding = glm::cross(t.p[1] - t.p[0], t.p[2] - t.p[0]);
        const float area = 0.5f * glm::length(winding);
        const glm::vec3 normal =
            t.normal != glm::vec3(0.0f) ? glm::normalize(t.normal) : winding / (2.0f * area);
        const size_t k = subdivisions(t, spacing);
        const glm::vec3 flux = kPi * t.radiance * area / float(k * k);
        // Barycentric grid of step 1/k: the upward triangles (a, b), (a+1, b), (a, b+1) and the
        // downward ones (a+1, b), (a+1, b+1), (a, b+1) tile the triangle in k^2 of equal area.
        const glm::vec3 u = (t.p[1] - t.p[0]) / float(k), v = (t.p[2] - t.p[0]) / float(k);
        const glm::vec2 du = (t.uv[1] - t.uv[0]) / float(k), dv = (t.uv[2] - t.uv[0]) / float(k);
        // The point at barycentric steps (a, b) from p[0], its texture's colour there.
        const auto add = [&](float a, float b) {
            const glm::vec3 f =
                t.texture ? flux * texture_colour(*t.texture, t.uv[0] + a * du + b * dv) : flux;
            if (f != glm::vec3(0.0f)) out.points.push_back({t.p[0] + a * u + b * v, normal, f});
        };
        for (size_t a = 0; a < k; ++a) {
            for (size_t b = 0; a + b < k; ++b) {
                add(float(a) + 1.0f / 3.0f, float(b) + 1.0f / 3.0f);
                if (a + b + 1 < k) add(float(a) + 2.0f / 3.0f, float(b) + 2.0f / 3.0f);
            }
        }
    }
    return out;
}

}  // namespace lpv
