// lpv.sky.depth and lpv.sky (Settings::sky_light): the sky light's volume. The depth views first,
// the scene drawn once per view and direction towards the sky, instanced into the tiles of one
// atlas (shaders/lpv/sky_depth.vert; a row of tiles per view, the cascades that hold the whole
// scene sharing one, lpv::sky_uniforms); then, per cell of the propagation box, the SH of the
// sky its centre sees along those directions (shaders/lpv/sky_visibility.comp), per unit of the
// sky's radiance. Writes lpv.sky in the volumes' layout; the resolve adds its light
// (resolve.comp, LPV_SKY).
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "engine/vk/context.hpp"
#include "frame.hpp"
#include "geometry_pass.hpp"

namespace lpv {

using eng::rg::ImageHandle;
using eng::rg::ImageInfo;

void LpvModule::add_sky(eng::rg::RenderGraph& graph, const FramePtr& f) {
    const std::string node = f->names("sky");
    if (!f->geometry) eng::fail("{} needs geometry (FrameInputs::scene or ::geometry)", node);
    const uint32_t n = f->settings.grid, count = f->settings.cascades;
    const uint32_t tile = f->sky.dims.z, directions = f->sky.dims.x;
    const uint32_t rows = uint32_t(f->sky.reach[0].w);
    if (rows == 0 || rows > count) eng::fail("{}: {} rows of sky views", node, rows);
    const uint32_t width = tile * directions, height = tile * rows;
    const uint32_t limit = context_.info().limits.maxImageDimension2D;
    if (width > limit || height > limit) {
        eng::fail(
            "{}: its depth views need a {}x{} atlas ({} directions x {} texels, {} views), "
            "more than this device's maxImageDimension2D ({}); use fewer cells per axis",
            node, width, height, directions, tile, rows, limit);
    }

    struct Depth {
        ImageHandle atlas;
    };
    const Depth& depth = graph.add_graphics_node<Depth>(
        node + ".depth",
        [&](eng::rg::NodeBuilder& b, Depth& d) {
            d.atlas =
                b.depth(b.create_image(node + ".depth",
                                       ImageInfo::image_2d(VK_FORMAT_D32_SFLOAT, width, height)),
                        eng::rg::Attachment::cleared_depth(1.0f));
        },
        [f, node, directions, rows](const Depth&, eng::rg::NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "lpv/sky_depth.vert";
            desc.depth_test = desc.depth_write = true;
            desc.depth_compare = VK_COMPARE_OP_LESS;
            ModuleGeometryPass pass(ctx, node + ".depth", desc, {0, ctx.uniform(f->sky)},
                                    directions * rows, false);
            f->geometry->draw(pass);
        });

    struct Visibility {
        ImageHandle atlas, volume;
    };
    const Visibility& vis = graph.add_compute_node<Visibility>(
        node,
        [&](eng::rg::NodeBuilder& b, Visibility& d) {
            d.atlas = b.read(depth.atlas);
            d.volume = b.write(b.create_image(f->names.sky, f->volume_info()));
        },
        [this, f, n, count](const Visibility& d, eng::rg::NodeContext& ctx) {
            ctx.bind(ctx.compute_pipeline("lpv/sky_visibility." + std::string(f->format_suffix()) +
                                          ".comp"),
                     {{0, ctx.uniform(f->uniforms)},
                      {1, d.atlas, point_.handle()},
                      {2, d.volume},
                      {3, ctx.uniform(f->sky)}});
            ctx.dispatch_threads(n * count, n, n);
        });
    graph.blackboard().put(f->names.sky, vis.volume);
}

}  // namespace lpv
