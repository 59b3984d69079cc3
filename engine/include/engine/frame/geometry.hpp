#pragma once
// Geometry that a module draws with its own pipelines from buffers someone else owns: the host's
// meshes for the GI's reflective shadow maps and geometry volume, or the engine's own GpuScene
// (GpuScene::geometry). The module records; the owner keeps the buffers and images alive and
// unchanged until the frame that drew them has finished on the GPU.
//
// The contract of a mesh (what a host's buffers must hold):
//   indexed triangle lists, counter-clockwise or not (no culling);
//   positions R32G32B32_SFLOAT in model space, normals R32G32B32_SFLOAT (unit length after the
//   model matrix's inverse transpose; the RSM needs them), interleaved in one vertex buffer or not
//   (one binding per attribute; `stride` for all of them);
//   uvs R32G32_SFLOAT, optional: with none the base colour texture is not sampled;
//   the vertex and index buffers made with VERTEX_BUFFER / INDEX_BUFFER usage;
//   the base colour texture, when given, an sRGB (or linear) image view in SHADER_READ_ONLY_OPTIMAL
//   with its sampler.
// Nothing here is declared to the render graph: the module treats the buffers as static for the
// frame, as it does the engine's own GpuScene.
#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <optional>

#include "engine/scene/scene.hpp"
#include "engine/util/glm.hpp"

namespace eng::frame {

struct MeshBuffers {
    VkBuffer vertex_buffer = VK_NULL_HANDLE;
    VkDeviceSize vertex_offset = 0;  // where vertex 0 starts, bytes
    uint32_t stride = 0;             // bytes between two vertices
    uint32_t position_offset = 0;    // bytes within a vertex
    uint32_t normal_offset = 12;
    std::optional<uint32_t> uv_offset;
    VkBuffer index_buffer = VK_NULL_HANDLE;
    VkDeviceSize index_offset = 0;
    VkIndexType index_type = VK_INDEX_TYPE_UINT32;
    uint32_t first_index = 0;
    uint32_t index_count = 0;
    int32_t vertex_base = 0;  // added to every index
};

struct MeshDraw {
    MeshBuffers mesh;
    glm::mat4 model{1.0f};  // model to world
    // Linear diffuse albedo: the base colour times (1 - metallic), since the RSM reflects only
    // the diffuse light, and times (1 - transmission) for a translucent sheet; multiplies the
    // texture.
    glm::vec4 base_color{1.0f};
    // A translucent sheet's diffuse transmittance per channel (transmission times its colour,
    // scene::Material): the sunlight it passes to its other side (lpv::Settings::translucency).
    glm::vec3 transmitted{0.0f};
    VkImageView base_color_texture = VK_NULL_HANDLE;  // needs mesh.uv_offset and a sampler
    VkSampler sampler = VK_NULL_HANDLE;
};

// What a module hands to the geometry's draw function: draw() records one mesh with the module's
// pipeline for that vertex layout (pipelines are cached per layout). Called at record time, on
// the thread that records the graph.
class GeometryPass {
public:
    virtual ~GeometryPass() = default;
    // Checks the draw against the mesh contract (a named error on a null buffer, a zero stride or
    // an index type it cannot read) and records it.
    virtual void draw(const MeshDraw& draw) = 0;
    // False when the pass reads positions only (voxelization): normals, uvs and colours are then
    // ignored, and a host may skip work it does only for them.
    virtual bool reads_surface() const = 0;
    // Which pass this is ("lpv.rsm", "lpv.voxelize"), for a host that draws them differently.
    virtual const char* name() const = 0;
};

// The geometry of a frame: a function that draws all of it into a pass (called once per pass that
// needs it), and the world-space bounds of what it draws (the GI places its reflective shadow maps
// and propagates its light within them and, by default, sizes its cells from them).
struct Geometry {
    std::function<void(GeometryPass&)> draw;
    scene::Bounds bounds;
    // The bounds without the few tall or far things that stand out of the rest (for the automatic
    // cell size; scene::robust_bounds for a Scene). Empty: the bounds.
    std::optional<scene::Bounds> robust_bounds;
    // Changes whenever what draw() draws changes (a mesh moved, appeared or went): a module that
    // keeps results across frames (the GI's volumes) reuses them only while it stays the same.
    // 0: unknown, nothing is reused.
    uint64_t version = 0;
};

// Throws eng::Error naming the field and the fix when a draw breaks the mesh contract.
void check_mesh_draw(const MeshDraw& draw, const char* pass);

}  // namespace eng::frame
