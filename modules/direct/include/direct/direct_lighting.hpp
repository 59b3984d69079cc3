#pragma once
// The direct lighting module. Its nodes and their contract (blackboard names):
//
//   direct.shadows  (graphics, one pass per cascade)  -> "shadow.map"  D32 2D array
//   direct.gbuffer  (graphics)                         -> "gbuffer.albedo" (RGBA8 sRGB, a =
//   metallic)
//                                                         "gbuffer.normal" (RGBA16F world normal, w
//                                                         = roughness) "gbuffer.depth"  (D32)
//   direct.shade    (compute)  gbuffer.*, shadow.map   -> "lighting.direct" (RGBA16F radiance)
//   direct.compose  (compute)  lighting.direct [+ lighting.indirect if published] -> "frame.hdr"
//   direct.tonemap  (graphics) frame.hdr [, "frame.target" if published] -> "frame.ldr"
//
// Variants: stage "direct" = {shadows, gbuffer, shade}; stage "output" = {compose, tonemap}.
// The caller sets the frame's inputs (scene, camera, sun, size) before building the graph.
#include <optional>
#include <string_view>
#include <vector>

#include "direct/cascades.hpp"
#include "direct/frame_uniforms.hpp"
#include "engine/frame/gbuffer.hpp"
#include "engine/image/image.hpp"
#include "engine/module/registry.hpp"
#include "engine/scene/camera.hpp"
#include "engine/scene/gpu_scene.hpp"
#include "engine/vk/resources.hpp"
#include "engine/vk/shaders.hpp"

namespace direct {

namespace names {
inline constexpr const char* kShadowMap = "shadow.map";
// The G-buffer and lighting layers: the frame contract (engine/frame/gbuffer.hpp).
inline constexpr const char* kAlbedo = eng::frame::kAlbedo;
inline constexpr const char* kNormal = eng::frame::kNormal;
inline constexpr const char* kDepth = eng::frame::kDepth;
inline constexpr const char* kDirect = eng::frame::kDirect;
inline constexpr const char* kIndirect = eng::frame::kIndirect;
// Emitted radiance (glTF emissiveFactor x emissiveStrength) of what the camera sees: the direct
// module's own G-buffer target, written only for a scene with an emissive material.
inline constexpr const char* kEmission = "gbuffer.emission";
inline constexpr const char* kFrameHdr = "frame.hdr";
inline constexpr const char* kFrameTarget = "frame.target";
inline constexpr const char* kFrameLdr = "frame.ldr";
}  // namespace names

inline constexpr VkFormat kAlbedoFormat = eng::frame::kAlbedoFormat;
inline constexpr VkFormat kNormalFormat = eng::frame::kNormalFormat;
inline constexpr VkFormat kDepthFormat = eng::frame::kDepthFormat;
inline constexpr VkFormat kHdrFormat = eng::frame::kHdrFormat;
inline constexpr VkFormat kLdrFormat = VK_FORMAT_R8G8B8A8_SRGB;

struct ToneMapSettings {
    float exposure = 1.0f;
    eng::img::ToneMap op = eng::img::ToneMap::Aces;
};

struct FrameInputs {
    const eng::scene::GpuScene* scene = nullptr;
    eng::scene::CameraMatrices camera;
    eng::scene::DirectionalLight sun;
    VkExtent2D resolution{0, 0};
};

// The module's SPIR-V (shaders/direct/), embedded in it; the module's constructor registers it.
std::span<const eng::vk::EmbeddedShader> embedded_shaders();

class DirectLightingModule final : public eng::mod::Module {
public:
    explicit DirectLightingModule(eng::vk::Context& context);

    std::string_view name() const override { return "direct"; }
    void register_nodes(eng::mod::Registry& registry) override;

    // Before building each frame's graph.
    void set_frame(const FrameInputs& inputs);
    const FrameInputs& frame() const { return frame_; }
    const std::vector<Cascade>& cascades() const { return cascades_; }
    const FrameUniforms& uniforms() const { return uniforms_; }

    ShadowSettings shadows;
    ToneMapSettings tonemap;

private:
    void add_shadows(eng::rg::RenderGraph& graph);
    void add_gbuffer(eng::rg::RenderGraph& graph);
    void add_shade(eng::rg::RenderGraph& graph);
    void add_compose(eng::rg::RenderGraph& graph);
    void add_tonemap(eng::rg::RenderGraph& graph);
    const eng::scene::GpuScene& scene() const;

    FrameInputs frame_;
    std::vector<Cascade> cascades_;
    FrameUniforms uniforms_;
    eng::vk::Sampler point_;
    eng::vk::Sampler linear_;
    eng::vk::Sampler shadow_;
};

}  // namespace direct
