// lpv.voxelize: the geometry volume from the scene's geometry, whatever the sun and the camera
// see (lpv_math.h, face coverage). Three graph nodes:
//   lpv.voxelize.clear  (transfer) zeroes the coverage buffer;
//   lpv.voxelize        (graphics) draws the scene once per voxelization tile and axis,
//                       instanced, each instance orthographically onto an R x R tile of a wide
//                       target (R = 2N pixels on its grid, voxel_grids: a cascade's own puts 4
//                       on a face, and the cascades holding the whole scene share one tile);
//                       every fragment adds its pixel's share of a face to the face between the
//                       cell centres around it, in every cascade that reads its tile
//                       (voxelize.vert/.frag);
//   lpv.voxelize.pack   (compute) writes the sums, at most 1, into lpv.gv, and where on each
//                       face its blockers lie into lpv.gv.offset.
// The paper fills the GV from the RSM's and the G-buffer's texels instead: then a wall that
// neither the sun nor the camera sees (the far side of a closed room) blocks nothing, and light
// left the divided room of the truth kit through its unseen walls and came back in elsewhere.
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "frame.hpp"
#include "geometry_pass.hpp"
#include "lpv/cascades.hpp"
#include "volumes.hpp"

namespace lpv {

using eng::rg::Attachment;
using eng::rg::BufferHandle;
using eng::rg::ImageHandle;
using eng::rg::Usage;

void LpvModule::add_voxelize(eng::rg::RenderGraph& graph, const FramePtr& f) {
    const std::string node = f->names("voxelize");
    if (!f->geometry) eng::fail("{} needs geometry (FrameInputs::scene or ::geometry)", node);
    const uint32_t n = f->settings.grid, count = f->settings.cascades, tile = n * kVoxelSamples;
    const uint32_t tiles = uint32_t(f->uniforms.cascade[0].voxel.z);
    if (tiles == 0 || tiles > count) eng::fail("{}: {} voxelization tiles", node, tiles);
    const VkDeviceSize cells = VkDeviceSize(n) * n * n * count;
    const std::string kind = f->float_atomics ? "float" : "int";
    // Settings::bounces: the covering surfaces' albedo too, 4 more floats per cell, and
    // lpv.albedo.
    const bool albedo = f->settings.bounces > 1;
    const VkDeviceSize floats = albedo ? kGvFloats + kGvAlbedoFloats : kGvFloats;
    const std::string variant = albedo ? ".albedo" : "";

    struct Clear {
        BufferHandle coverage;
    };
    const Clear& clear = graph.add_transfer_node<Clear>(
        node + ".clear",
        [&](eng::rg::NodeBuilder& b, Clear& d) {
            d.coverage =
                b.write(b.create_buffer(node + ".coverage", {cells * floats * sizeof(float)}),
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
        node,
        [&](eng::rg::NodeBuilder& b, Raster& d) {
            d.coverage = b.modify(clear.coverage, Usage::Atomic);
            // Nothing is drawn into it; it gives the pass its render area.
            d.target = b.color(
                b.create_image(node + ".target", eng::rg::ImageInfo::image_2d(
                                                     VK_FORMAT_R8_UNORM, 3 * tiles * tile, tile)),
                Attachment::cleared());
        },
        [f, tiles, kind, node, variant](const Raster& d, eng::rg::NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "lpv/voxelize.vert";
            desc.fragment = "lpv/voxelize." + kind + variant + ".frag";
            // The coverage buffer is binding 1 of every pipeline the pass binds: give it with
            // the uniforms (ModuleGeometryPass binds both when the layout changes).
            ModuleGeometryPass pass(ctx, node, desc, {0, ctx.uniform(f->uniforms)}, 3 * tiles,
                                    false);
            pass.set_storage(d.coverage);
            f->geometry->draw(pass);
        });

    struct Pack {
        BufferHandle coverage;
        ImageHandle gv, offset, albedo;
    };
    const Pack& pack = graph.add_compute_node<Pack>(
        node + ".pack",
        [&](eng::rg::NodeBuilder& b, Pack& d) {
            d.coverage = b.read(raster.coverage, Usage::StorageRead);
            d.gv = b.write(b.create_image(f->names.gv, f->volume_info()));
            d.offset = b.write(b.create_image(f->names.gv_offset, f->volume_info()));
            if (albedo) d.albedo = b.write(b.create_image(f->names("albedo"), f->volume_info()));
        },
        [f, n, count, kind, variant, albedo](const Pack& d, eng::rg::NodeContext& ctx) {
            std::vector<eng::rg::Binding> bindings{
                {0, ctx.uniform(f->uniforms)}, {1, d.coverage}, {2, d.gv}, {4, d.offset}};
            if (albedo) bindings.push_back({3, d.albedo});
            ctx.bind(ctx.compute_pipeline("lpv/voxelize_pack." + kind + "." + f->format_suffix() +
                                          variant + ".comp"),
                     bindings);
            ctx.dispatch_threads(n * count, n, n);
        });
    graph.blackboard().put(f->names.gv, pack.gv);
    graph.blackboard().put(f->names.gv_offset, pack.offset);
    if (albedo) graph.blackboard().put(f->names("albedo"), pack.albedo);
}

}  // namespace lpv
