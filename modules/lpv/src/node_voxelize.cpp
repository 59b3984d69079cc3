// lpv.voxelize: the geometry volume from the scene's geometry, whatever the sun and the camera
// see (lpv_math.h, face coverage). Three graph nodes:
//   lpv.voxelize.clear  (transfer) zeroes the coverage buffer;
//   lpv.voxelize        (graphics) draws the scene once per cascade and axis, instanced, each
//                       instance orthographically onto an R x R tile of a wide target (R = 2N:
//                       a face is 4 pixels); every fragment adds its pixel's share of a face to
//                       the face between the cell centres around it (voxelize.vert/.frag);
//   lpv.voxelize.pack   (compute) writes the sums, at most 1, into lpv.gv.
// The paper fills the GV from the RSM's and the G-buffer's texels instead: then a wall that
// neither the sun nor the camera sees (the far side of a closed room) blocks nothing, and light
// left the divided room of the truth kit through its unseen walls and came back in elsewhere.
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "lpv/lpv_module.hpp"
#include "volumes.hpp"

namespace lpv {

using eng::rg::Attachment;
using eng::rg::BufferHandle;
using eng::rg::ImageHandle;
using eng::rg::Usage;

namespace {

// Pixels per cell of a voxelization tile.
constexpr uint32_t kVoxelSamples = 2;

}  // namespace

void LpvModule::add_voxelize(eng::rg::RenderGraph& graph) {
    if (!frame_.scene) eng::fail("lpv.voxelize needs a scene (set_frame)");
    const uint32_t n = settings.grid, count = settings.cascades, tile = n * kVoxelSamples;
    const VkDeviceSize cells = VkDeviceSize(n) * n * n * count;
    const std::string kind = float_atomics() ? "float" : "int";

    struct Clear {
        BufferHandle coverage;
    };
    const Clear& clear = graph.add_transfer_node<Clear>(
        "lpv.voxelize.clear",
        [&](eng::rg::NodeBuilder& b, Clear& d) {
            d.coverage = b.write(
                b.create_buffer("lpv.voxelize.coverage", {cells * kGvFloats * sizeof(float)}),
                Usage::TransferDst);
        },
        [](const Clear& d, eng::rg::NodeContext& ctx) {
            vkCmdFillBuffer(ctx.cmd(), ctx.buffer(d.coverage), 0, VK_WHOLE_SIZE, 0);
        });

    struct Raster {
        BufferHandle coverage;
        ImageHandle target;
    };
    const Raster& raster = graph.add_graphics_node<Raster>(
        "lpv.voxelize",
        [&](eng::rg::NodeBuilder& b, Raster& d) {
            d.coverage = b.modify(clear.coverage, Usage::Atomic);
            // Nothing is drawn into it; it gives the pass its render area.
            d.target = b.color(b.create_image("lpv.voxelize.target",
                                              eng::rg::ImageInfo::image_2d(VK_FORMAT_R8_UNORM,
                                                                           3 * count * tile, tile)),
                               Attachment::cleared());
        },
        [this, n, tile, kind](const Raster& d, eng::rg::NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "lpv/voxelize.vert";
            desc.fragment = "lpv/voxelize." + kind + ".frag";
            desc.vertex_input = eng::scene::GpuScene::position_input();
            ctx.bind(ctx.graphics_pipeline(desc), {{0, ctx.uniform(uniforms_)}, {1, d.coverage}});
            const float cells_per_pixel = float(n) / float(tile);
            ctx.push(cells_per_pixel * cells_per_pixel);
            frame_.scene->draw(
                ctx, [](const eng::scene::Draw&, const eng::scene::Material&) {},
                3 * settings.cascades);
        });

    struct Pack {
        BufferHandle coverage;
        ImageHandle gv;
    };
    const Pack& pack = graph.add_compute_node<Pack>(
        "lpv.voxelize.pack",
        [&](eng::rg::NodeBuilder& b, Pack& d) {
            d.coverage = b.read(raster.coverage, Usage::StorageRead);
            d.gv = b.write(b.create_image(names::kGv, volume_info()));
        },
        [this, n, count, kind](const Pack& d, eng::rg::NodeContext& ctx) {
            ctx.bind(
                ctx.compute_pipeline("lpv/voxelize_pack." + kind + "." + format_suffix() + ".comp"),
                {{0, ctx.uniform(uniforms_)}, {1, d.coverage}, {2, d.gv}});
            ctx.dispatch_threads(n * count, n, n);
        });
    graph.blackboard().put(names::kGv, pack.gv);
}

}  // namespace lpv
