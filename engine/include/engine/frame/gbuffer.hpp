#pragma once
// The frame contract between modules: the render-graph blackboard names and formats of the
// G-buffer and of the lighting layers. The direct-lighting module writes the G-buffer and reads
// the indirect layer; the GI module reads the G-buffer and writes the indirect layer; a host
// that has its own G-buffer pass imports its images under these names (RenderGraph::
// import_image, then the blackboard) instead of running the direct module. Neither module
// depends on the other: both depend on this header.
//
// Encodings (what a host's images must hold):
//   albedo  kAlbedoFormat (sRGB): rgb = base colour (linear after the sRGB decode), a = metallic.
//   normal  kNormalFormat: xyz = unit world-space shading normal (facing the camera on two-sided
//           surfaces), w = roughness.
//   depth   kDepthFormat: the camera's depth, 0 at the near plane and 1 at the far plane
//           (Vulkan's 0..1 clip depth), 1 where no surface was drawn; or reversed-Z (1 near,
//           0 far and where nothing was drawn) where the consumer is told so (the GI's
//           lpv::DepthConvention). Together with the camera's inverse view-projection that wrote
//           it, it gives the world position.
//   indirect, direct: kHdrFormat, linear radiance (W / (m^2 sr)), rgb; a unused.
#include <vulkan/vulkan.h>

#include <string_view>

namespace eng::frame {

inline constexpr const char* kAlbedo = "gbuffer.albedo";
inline constexpr const char* kNormal = "gbuffer.normal";
inline constexpr const char* kDepth = "gbuffer.depth";
inline constexpr const char* kDirect = "lighting.direct";
inline constexpr const char* kIndirect = "lighting.indirect";

inline constexpr VkFormat kAlbedoFormat = VK_FORMAT_R8G8B8A8_SRGB;
inline constexpr VkFormat kNormalFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
inline constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
inline constexpr VkFormat kHdrFormat = VK_FORMAT_R16G16B16A16_SFLOAT;

}  // namespace eng::frame

namespace eng::rg {
class RenderGraph;
}

namespace eng::frame {

// A consumer's check of a G-buffer image on the graph's blackboard: present, in `format`, and of
// `extent` (2D). Throws eng::Error naming the consumer, the blackboard name, what it found and
// what the contract needs, so that a host's import with the wrong format fails when the graph is
// set up, not as a validation error or a wrong image.
void check_gbuffer_image(const rg::RenderGraph& graph, std::string_view name, VkFormat format,
                         VkExtent2D extent, std::string_view consumer);

}  // namespace eng::frame
