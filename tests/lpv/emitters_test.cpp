// Emissive surfaces as light sources (lpv/emitters.hpp): the triangles an engine scene's emissive
// materials make, and their sampling into points whose flux sums to pi L A.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/util/error.hpp"
#include "lpv/emitters.hpp"

namespace {

constexpr double kPi = 3.14159265358979;

// A 1 m x 0.5 m rectangle in the plane y = 2, facing down, as two triangles.
std::vector<lpv::EmissiveTriangle> panel(glm::vec3 radiance) {
    const glm::vec3 a(0, 2, 0), b(1, 2, 0), c(1, 2, 0.5f), d(0, 2, 0.5f);
    const glm::vec3 down(0, -1, 0);
    return {{{a, b, c}, down, radiance}, {{a, c, d}, down, radiance}};
}

glm::dvec3 total_flux(const lpv::EmitterPoints& e) {
    glm::dvec3 sum(0.0);
    for (const lpv::Vpl& p : e.points) sum += glm::dvec3(p.flux);
    return sum;
}

TEST(Emitters, ThePointsCarryPiLATheirTrianglesNormalAndCoverTheTriangleEvenly) {
    const glm::vec3 radiance(2.0f, 1.0f, 0.5f);
    const auto triangles = panel(radiance);
    for (const float spacing : {2.0f, 0.3f, 0.1f, 0.037f}) {
        SCOPED_TRACE(spacing);
        const lpv::EmitterPoints e = lpv::sample_emitters(triangles, spacing);
        // k subdivisions per edge of the longest edge (the diagonal, 1.118 m): k^2 per triangle.
        const size_t k = size_t(std::ceil(std::sqrt(1.25) / spacing));
        ASSERT_EQ(e.points.size(), 2 * k * k);
        EXPECT_EQ(e.spacing, spacing);
        EXPECT_EQ(e.peak_radiance, radiance);
        const glm::dvec3 expected = kPi * glm::dvec3(radiance) * 0.5;  // A = 0.5 m^2
        const glm::dvec3 flux = total_flux(e);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(flux[c] / expected[c], 1.0, 1e-5) << c;
        glm::dvec3 centroid(0.0);
        for (const lpv::Vpl& p : e.points) {
            EXPECT_EQ(p.normal, glm::vec3(0, -1, 0));
            EXPECT_FLOAT_EQ(p.position.y, 2.0f);
            EXPECT_TRUE(p.position.x > 0.0f && p.position.x < 1.0f) << p.position.x;
            EXPECT_TRUE(p.position.z > 0.0f && p.position.z < 0.5f) << p.position.z;
            centroid += glm::dvec3(p.position) / double(e.points.size());
        }
        // Equal areas at their centroids: the points' mean is the rectangle's centre.
        EXPECT_NEAR(centroid.x, 0.5, 1e-5);
        EXPECT_NEAR(centroid.z, 0.25, 1e-5);
    }
}

TEST(Emitters, TooManyPointsWidenTheSpacingAndKeepTheFlux) {
    const auto triangles = panel(glm::vec3(1.0f));
    const lpv::EmitterPoints e = lpv::sample_emitters(triangles, 0.001f, 500);
    EXPECT_LE(e.points.size(), 500u);
    EXPECT_GT(e.points.size(), 100u) << "widened no more than needed";
    EXPECT_GT(e.spacing, 0.001f);
    EXPECT_NEAR(total_flux(e).r / (kPi * 0.5), 1.0, 1e-5);
}

TEST(Emitters, NoRadianceOrNoAreaMakesNoPointsAndAZeroNormalIsTheWindings) {
    std::vector<lpv::EmissiveTriangle> t = panel(glm::vec3(0.0f));
    t.push_back({{glm::vec3(0), glm::vec3(1, 0, 0), glm::vec3(2, 0, 0)}, {}, glm::vec3(1.0f)});
    EXPECT_TRUE(lpv::sample_emitters(t, 0.1f).points.empty());
    // Counter-clockwise seen from +z.
    const lpv::EmissiveTriangle ccw{
        {glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)}, {}, glm::vec3(1.0f)};
    const lpv::EmitterPoints e = lpv::sample_emitters(std::span(&ccw, 1), 10.0f);
    ASSERT_EQ(e.points.size(), 1u);
    EXPECT_EQ(e.points[0].normal, glm::vec3(0, 0, 1));
    EXPECT_NEAR(e.points[0].position.x, 1.0 / 3.0, 1e-6);
    EXPECT_NEAR(e.points[0].flux.g, kPi * 0.5, 1e-5);
}

TEST(Emitters, ATextureTintsEveryPointAsTheGbufferSamplesItAndItsBlackTexelsMakeNone) {
    // 2 x 1: black on the left, sRGB (255, 188, 0) on the right, linear (1, 0.503, 0).
    eng::scene::Texture texture{"glow", 2, 1, {0, 0, 0, 255, 255, 188, 0, 255}, true};
    auto t = panel(glm::vec3(2.0f));
    for (lpv::EmissiveTriangle& e : t) {
        e.texture = &texture;
        for (glm::vec2& uv : e.uv) uv = glm::vec2(0.75f, 0.5f);  // the right texel's centre
    }
    const lpv::EmitterPoints lit = lpv::sample_emitters(t, 0.1f);
    const glm::dvec3 flux = total_flux(lit);
    const double expected = kPi * 2.0 * 0.5;
    EXPECT_NEAR(flux.r / expected, 1.0, 1e-5);
    EXPECT_NEAR(flux.g / expected, std::pow((188 / 255.0 + 0.055) / 1.055, 2.4), 1e-5);
    EXPECT_EQ(flux.b, 0.0);
    // Repeating: the same texel one texture further along.
    for (lpv::EmissiveTriangle& e : t) {
        for (glm::vec2& uv : e.uv) uv = glm::vec2(-1.25f, 3.5f);
    }
    EXPECT_NEAR(total_flux(lpv::sample_emitters(t, 0.1f)).r / expected, 1.0, 1e-5);
    // On the black texel's centre, nothing.
    for (lpv::EmissiveTriangle& e : t) {
        for (glm::vec2& uv : e.uv) uv = glm::vec2(0.25f, 0.5f);
    }
    EXPECT_TRUE(lpv::sample_emitters(t, 0.1f).points.empty());
    // Bilinear between the two: across the triangle's uvs from one centre to the other, the
    // mean is half.
    t = panel(glm::vec3(2.0f));
    for (lpv::EmissiveTriangle& e : t) {
        e.texture = &texture;
        for (int k = 0; k < 3; ++k) e.uv[k] = glm::vec2(0.25f + 0.5f * e.p[k].x, 0.5f);
    }
    EXPECT_NEAR(total_flux(lpv::sample_emitters(t, 0.01f)).r / expected, 0.5, 1e-3);
    texture.rgba8.pop_back();
    try {
        lpv::sample_emitters(t, 0.1f);
        ADD_FAILURE() << "accepted a texture short of a byte";
    } catch (const eng::Error& e) {
        EXPECT_NE(std::string(e.what()).find("texture 'glow' has 7 bytes for 2 x 1"),
                  std::string::npos)
            << e.what();
    }
}

void expect_refused(std::vector<lpv::EmissiveTriangle> t, float spacing, const char* what) {
    try {
        lpv::sample_emitters(t, spacing);
        ADD_FAILURE() << "accepted " << what;
    } catch (const eng::Error& e) {
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
}

TEST(Emitters, BadTrianglesAndSpacingsAreNamedErrors) {
    auto t = panel(glm::vec3(1.0f));
    t[1].p[2].x = std::nanf("");
    expect_refused(t, 0.1f, "triangle 1 has a position, normal or uv that is not finite");
    t = panel(glm::vec3(1.0f, -1.0f, 0.0f));
    expect_refused(t, 0.1f, "triangle 0 has the radiance (1, -1, 0)");
    t = panel(glm::vec3(1e6f));
    expect_refused(t, 0.1f, "kMaxEmission");
    t = panel(glm::vec3(std::numeric_limits<float>::infinity()));
    expect_refused(t, 0.1f, "must be finite");
    expect_refused(panel(glm::vec3(1.0f)), 0.0f, "spacing 0 is not a positive length");
    expect_refused(panel(glm::vec3(1.0f)), std::nanf(""), "is not a positive length");
}

TEST(Emitters, AScenesEmissiveDrawsEmitTowardsTheirVertexNormals) {
    eng::scene::Scene s;
    s.materials.push_back({"plain"});
    eng::scene::Material lamp{"lamp"};
    lamp.emissive = glm::vec3(5.0f, 4.0f, 3.0f);
    s.materials.push_back(lamp);
    // A quad facing down by its normals, its two triangles wound opposite ways, and a plain
    // triangle beside it.
    const glm::vec3 down(0, -1, 0);
    for (const glm::vec3 p :
         {glm::vec3(0, 1, 0), glm::vec3(1, 1, 0), glm::vec3(1, 1, 1), glm::vec3(0, 1, 1)}) {
        s.vertices.push_back({p, down, glm::vec2(0)});
    }
    s.vertices.push_back({glm::vec3(5, 0, 0), glm::vec3(0, 1, 0), glm::vec2(0)});
    s.indices = {0, 1, 2, 0, 3, 2, 0, 1, 4};
    s.draws = {{0, 6, 1, 0}, {6, 3, 0, 0}};
    const std::vector<lpv::EmissiveTriangle> t = lpv::scene_emitters(s);
    ASSERT_EQ(t.size(), 2u);
    for (const lpv::EmissiveTriangle& e : t) {
        EXPECT_EQ(e.normal, down);
        EXPECT_EQ(e.radiance, lamp.emissive);
    }
    const lpv::EmitterPoints points = lpv::sample_emitters(t, 0.25f);
    EXPECT_NEAR(total_flux(points).r / (kPi * 5.0), 1.0, 1e-5);
}

}  // namespace
