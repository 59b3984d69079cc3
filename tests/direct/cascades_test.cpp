// Cascaded shadow map fitting: coverage of the view frustum, stability as the camera moves.
#include <gtest/gtest.h>

#include <cmath>

#include "direct/cascades.hpp"
#include "engine/util/error.hpp"

namespace eng::test {
namespace {

scene::CameraMatrices camera_at(glm::vec3 position, glm::vec3 forward) {
    scene::Camera c;
    c.position = position;
    c.forward = glm::normalize(forward);
    c.up = glm::vec3(0, 1, 0);
    c.vertical_fov = glm::radians(60.0f);
    c.znear = 0.1f;
    c.zfar = 200.0f;
    return scene::camera_matrices(c, 16.0f / 9.0f);
}

const scene::Bounds kScene{{-15, 0, -7}, {15, 14, 7}};
const glm::vec3 kSun = glm::normalize(glm::vec3(-0.3f, -0.9f, 0.2f));

TEST(Cascades, CoverTheirSliceOfTheViewFrustum) {
    const auto cam = camera_at({0, 2, 5}, {0.3f, -0.1f, -1});
    direct::ShadowSettings s;
    const auto cascades = direct::compute_cascades(cam, kSun, kScene, s);
    ASSERT_EQ(cascades.size(), 6u);
    const float tan_y = std::tan(cam.vertical_fov * 0.5f), tan_x = tan_y * cam.aspect;
    const glm::mat4 inv_view = glm::inverse(cam.view);
    for (size_t i = 0; i < cascades.size(); ++i) {
        const auto& c = cascades[i];
        if (i > 0) {
            EXPECT_FLOAT_EQ(c.near_depth, cascades[i - 1].far_depth);
        }
        for (float depth : {c.near_depth, c.far_depth}) {
            for (float sx : {-1.0f, 1.0f}) {
                for (float sy : {-1.0f, 1.0f}) {
                    const glm::vec3 corner = glm::vec3(
                        inv_view * glm::vec4(sx * tan_x * depth, sy * tan_y * depth, -depth, 1));
                    const glm::vec4 clip = c.view_proj * glm::vec4(corner, 1.0f);
                    EXPECT_LE(std::abs(clip.x), 1.0f + 1e-4f) << "cascade " << i;
                    EXPECT_LE(std::abs(clip.y), 1.0f + 1e-4f) << "cascade " << i;
                    EXPECT_GE(clip.z, -1e-4f);
                    EXPECT_LE(clip.z, 1.0f + 1e-4f);
                }
            }
        }
    }
}

TEST(Cascades, DoNotChangeSizeWhenTheCameraTurns) {
    direct::ShadowSettings s;
    const auto a = direct::compute_cascades(camera_at({0, 2, 5}, {0, 0, -1}), kSun, kScene, s);
    const auto b =
        direct::compute_cascades(camera_at({0, 2, 5}, {1, 0.3f, -0.2f}), kSun, kScene, s);
    for (size_t i = 0; i < a.size(); ++i) {
        EXPECT_FLOAT_EQ(a[i].radius, b[i].radius);
        EXPECT_FLOAT_EQ(a[i].texel_world, b[i].texel_world);
    }
}

TEST(Cascades, MoveByWholeTexelsWhenTheCameraMoves) {
    // A fixed world point must land on the same sub-texel position in every frame: the shadow
    // map then samples the same depths and the shadow edges do not shimmer.
    direct::ShadowSettings s;
    const glm::vec4 point(1.234f, 0.5f, -3.21f, 1.0f);
    auto subtexel = [&](const direct::Cascade& c) {
        const glm::vec4 clip = c.view_proj * point;
        const glm::vec2 texel = (glm::vec2(clip) * 0.5f + 0.5f) * float(s.resolution);
        return texel - glm::floor(texel);
    };
    const auto first = direct::compute_cascades(camera_at({0, 2, 5}, {0, 0, -1}), kSun, kScene, s);
    for (float step : {0.013f, 0.171f, 0.5f, 1.37f}) {
        const auto moved =
            direct::compute_cascades(camera_at({step, 2, 5 - step}, {0, 0, -1}), kSun, kScene, s);
        for (size_t i = 0; i < first.size(); ++i) {
            const glm::vec2 d = subtexel(first[i]) - subtexel(moved[i]);
            const glm::vec2 wrapped = d - glm::round(d);
            EXPECT_NEAR(wrapped.x, 0.0f, 2e-3f) << "cascade " << i << " step " << step;
            EXPECT_NEAR(wrapped.y, 0.0f, 2e-3f) << "cascade " << i << " step " << step;
        }
    }
}

TEST(Cascades, AbsurdSettingsAreRefusedByName) {
    direct::ShadowSettings s;
    s.cascades = 0;
    EXPECT_THROW(direct::validate(s), Error);
    s.cascades = 9;
    EXPECT_THROW(direct::validate(s), Error);
    s.cascades = 6;
    s.resolution = 100000;
    try {
        direct::validate(s);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("resolution"), std::string::npos);
    }
}

}  // namespace
}  // namespace eng::test
