// lpv.rsm: the reflective shadow maps of every cascade in one instanced draw per mesh (tile c of
// one wide texture holds cascade c's light view; the paper found this faster than layering with a
// geometry shader), at rsm_render_size texels per tile. Reads nothing from the graph but a 1x1
// white texture of its own (for meshes without one); draws the frame's geometry
// (engine/frame/geometry.hpp); writes rsm.flux, rsm.normal, rsm.depth. Then lpv.rsm.vpls (where
// Settings::rsm_supersample k > 1) merges every k x k block of them into one VPL per cell its
// texels go into, of their summed flux: rsm.vpl.* (shaders/lpv/rsm_vpls.comp), which the
// injections read; at k = 1 the rendered images are the VPLs. The injection's node set adds
// it (LpvModule::add_injection, after the voxelization: see there why).
//
// Why render more texels than VPLs: a VPL's flux is its texel's area times what lit it, so the
// flux of a sunlit area is its count of lit texels, which at the VPLs' size moves with where the
// texel grid falls on the area's edges. Measured on the truth kit at 64^2 VPLs (lpv_score, its
// energy): cornell 0.75 with the grid at whole VPLs, 0.89 at the phase a mis-snapped grid gave,
// 0.78 at 48^2 and 0.92 at 256^2; rendered at 256^2 per tile and merged, 0.91, and at every
// RSM size from 32^2 to 512^2 within 2 % of that (tests/truth/README.md, "The RSM's texels and
// its VPLs").
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "frame.hpp"
#include "geometry_pass.hpp"

namespace lpv {

using eng::rg::Attachment;
using eng::rg::ImageHandle;
using eng::rg::ImageInfo;
using eng::rg::Usage;

void LpvModule::add_rsm(eng::rg::RenderGraph& graph, const FramePtr& f) {
    const std::string node = f->names("rsm");
    if (!f->geometry) eng::fail("{} needs geometry (FrameInputs::scene or ::geometry)", node);
    // One tile per distinct view: cascades that share a view share its tile (assign_rsm_tiles).
    const uint32_t size = rsm_render_size(f->settings), tiles = f->rsm_tiles();

    struct White {
        ImageHandle image;
    };
    const White& white = graph.add_transfer_node<White>(
        node + ".white",
        [&](eng::rg::NodeBuilder& b, White& d) {
            d.image = b.write(b.create_image(node + ".white",
                                             ImageInfo::image_2d(VK_FORMAT_R8G8B8A8_UNORM, 1, 1)),
                              Usage::TransferDst);
        },
        [](const White& d, eng::rg::NodeContext& ctx) {
            const VkClearColorValue one{{1.0f, 1.0f, 1.0f, 1.0f}};
            const VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
            vkCmdClearColorImage(ctx.cmd(), ctx.image(d.image),
                                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &one, 1, &all);
        });

    struct Data {
        ImageHandle white, flux, normal, depth;
        ImageHandle transmitted;  // Settings::translucency
    };
    const bool translucency = f->settings.translucency;
    const Data& data = graph.add_graphics_node<Data>(
        node,
        [&](eng::rg::NodeBuilder& b, Data& d) {
            const auto info = [&](VkFormat format) {
                return ImageInfo::image_2d(format, size * tiles, size);
            };
            d.white = b.read(white.image);
            d.flux = b.color(b.create_image(f->names.rsm_flux, info(VK_FORMAT_R16G16B16A16_SFLOAT)),
                             Attachment::cleared());
            d.normal =
                b.color(b.create_image(f->names.rsm_normal, info(VK_FORMAT_R16G16B16A16_SFLOAT)),
                        Attachment::cleared());
            if (translucency) {
                d.transmitted = b.color(
                    b.create_image(f->names.rsm_transmitted, info(VK_FORMAT_R16G16B16A16_SFLOAT)),
                    Attachment::cleared());
            }
            d.depth = b.depth(b.create_image(f->names.rsm_depth, info(VK_FORMAT_D32_SFLOAT)),
                              Attachment::cleared_depth(1.0f));
        },
        [this, f, tiles, node, translucency](const Data& d, eng::rg::NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "lpv/rsm.vert";
            desc.fragment = translucency ? "lpv/rsm.translucency.frag" : "lpv/rsm.frag";
            desc.depth_test = desc.depth_write = true;
            desc.depth_compare = VK_COMPARE_OP_LESS;
            ModuleGeometryPass pass(ctx, node, desc, {0, ctx.uniform(f->uniforms)}, tiles, true);
            pass.set_white(d.white, point_.handle());
            f->geometry->draw(pass);
        });
    auto& bb = graph.blackboard();
    bb.put(f->names.rsm_flux, data.flux);
    bb.put(f->names.rsm_normal, data.normal);
    bb.put(f->names.rsm_depth, data.depth);
    if (translucency) bb.put(f->names.rsm_transmitted, data.transmitted);
}

void LpvModule::add_rsm_vpls(eng::rg::RenderGraph& graph, const FramePtr& f) {
    auto& bb = graph.blackboard();
    const bool translucency = f->settings.translucency;
    if (rsm_supersample(f->settings) == 1) {
        bb.put(f->names.vpl_flux, bb.image(f->names.rsm_flux));
        bb.put(f->names.vpl_normal, bb.image(f->names.rsm_normal));
        bb.put(f->names.vpl_depth, bb.image(f->names.rsm_depth));
        if (translucency) bb.put(f->names.vpl_transmitted, bb.image(f->names.rsm_transmitted));
        return;
    }

    struct Vpls {
        ImageHandle flux, normal, depth, transmitted;  // the rendered RSM
        ImageHandle out_flux, out_normal, out_depth, out_transmitted;
    };
    const uint32_t vpls = f->settings.rsm_size, count = f->settings.cascades;
    const Vpls& merged = graph.add_compute_node<Vpls>(
        f->names("rsm.vpls"),
        [&](eng::rg::NodeBuilder& b, Vpls& d) {
            const auto info = [&](VkFormat format) {
                return ImageInfo::image_2d(format, vpls * count, vpls * rsm_vpl_slots(f->settings));
            };
            d.flux = b.read(bb.image(f->names.rsm_flux));
            d.normal = b.read(bb.image(f->names.rsm_normal));
            d.depth = b.read(bb.image(f->names.rsm_depth));
            // 32-bit: the sums and the offsets as the merge computed them (the CPU reference's).
            d.out_flux =
                b.write(b.create_image(f->names.vpl_flux, info(VK_FORMAT_R32G32B32A32_SFLOAT)));
            d.out_normal =
                b.write(b.create_image(f->names.vpl_normal, info(VK_FORMAT_R32G32B32A32_SFLOAT)));
            d.out_depth = b.write(b.create_image(f->names.vpl_depth, info(VK_FORMAT_R32_SFLOAT)));
            if (translucency) {
                d.transmitted = b.read(bb.image(f->names.rsm_transmitted));
                d.out_transmitted = b.write(
                    b.create_image(f->names.vpl_transmitted, info(VK_FORMAT_R32G32B32A32_SFLOAT)));
            }
        },
        [this, f, vpls, count, translucency](const Vpls& d, eng::rg::NodeContext& ctx) {
            const VkSampler point = point_.handle();
            std::vector<eng::rg::Binding> bindings{{0, ctx.uniform(f->uniforms)},
                                                   {1, d.flux, point},
                                                   {2, d.normal, point},
                                                   {3, d.depth, point},
                                                   {4, d.out_flux},
                                                   {5, d.out_normal},
                                                   {6, d.out_depth}};
            if (translucency) {
                bindings.push_back({7, d.transmitted, point});
                bindings.push_back({8, d.out_transmitted});
            }
            ctx.bind(ctx.compute_pipeline(translucency ? "lpv/rsm_vpls.translucency.comp"
                                                       : "lpv/rsm_vpls.comp"),
                     bindings);
            ctx.dispatch_threads(vpls * count, vpls);
        });
    bb.put(f->names.vpl_flux, merged.out_flux);
    bb.put(f->names.vpl_normal, merged.out_normal);
    bb.put(f->names.vpl_depth, merged.out_depth);
    if (translucency) bb.put(f->names.vpl_transmitted, merged.out_transmitted);
}

}  // namespace lpv
