// Settings::floor_volumes: the light volumes the floors read, "<instance>.floor.*". The frame's
// own injection, with the emitters that face up left out (kFlagFloorVolumes,
// lpv/inject_point.glsl), carried by the frame's propagator into Names::floor. Both read the
// frame's VPLs and geometry volume; they run on the frame the volumes are built for (every
// cascade, or those reuse rebuilds; in a registry build, the injection's and the propagation's
// nodes). The resolve reads them where a receiver is a floor (lpv_math.h, is_floor), side by
// side with the whole light in one set of images
// (add_floor_combine), so that each of its fetches reads one or the other per pixel.
#include "engine/graph/node_context.hpp"
#include "frame.hpp"
#include "volumes.hpp"

namespace lpv {

Names LpvModule::floor_names(const Names& frame) {
    Names floor(frame.instance + ".floor");
    for (std::string Names::*shared :
         {&Names::rsm_flux, &Names::rsm_normal, &Names::rsm_depth, &Names::rsm_transmitted,
          &Names::vpl_flux, &Names::vpl_normal, &Names::vpl_depth, &Names::vpl_transmitted,
          &Names::gv, &Names::gv_offset}) {
        floor.*shared = frame.*shared;
    }
    return floor;
}

LpvModule::FramePtr LpvModule::floor_frame(const FramePtr& f) {
    auto floor = std::make_shared<Frame>(*f);
    floor->names = floor_names(f->names);
    floor->uniforms.dims.w |= kFlagFloorVolumes;
    return floor;
}

void LpvModule::add_floor_propagation(eng::rg::RenderGraph& graph, const FramePtr& f,
                                      Propagator propagator) {
    const FramePtr floor = floor_frame(f);
    add_propagation(graph, floor, propagator);
    auto& bb = graph.blackboard();
    for (size_t i = 0; i < kVolumeImages; ++i) {
        bb.put(f->names.floor[i], bb.image(floor->names.accum[i]));
    }
}

std::array<std::string, kVolumeImages> LpvModule::add_floor_combine(eng::rg::RenderGraph& graph,
                                                                    const FramePtr& f) {
    auto& bb = graph.blackboard();
    const uint32_t width = f->settings.grid * f->settings.cascades, n = f->settings.grid;
    std::array<std::string, kVolumeImages> names;
    for (size_t i = 0; i < kVolumeImages; ++i) {
        names[i] = f->names(std::string("resolve.light.") + kVolumeSuffix[i]);
    }
    struct Data {
        eng::rg::ImageHandle all[kVolumeImages], floor[kVolumeImages], out[kVolumeImages];
    };
    const Data& data = graph.add_transfer_node<Data>(
        f->names("floor.combine"),
        [&](eng::rg::NodeBuilder& b, Data& d) {
            const eng::rg::ImageInfo info =
                eng::rg::ImageInfo::image_3d(f->volume_format(), 2 * width, n, n);
            for (size_t i = 0; i < kVolumeImages; ++i) {
                d.all[i] = b.read(bb.image(f->names.accum[i]), eng::rg::Usage::TransferSrc);
                d.floor[i] = b.read(bb.image(f->names.floor[i]), eng::rg::Usage::TransferSrc);
                d.out[i] = b.write(b.create_image(names[i], info), eng::rg::Usage::TransferDst);
            }
        },
        [width, n](const Data& d, eng::rg::NodeContext& ctx) {
            VkImageCopy region{};
            region.srcSubresource = region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            region.extent = {width, n, n};
            for (size_t i = 0; i < kVolumeImages; ++i) {
                region.dstOffset = {0, 0, 0};
                vkCmdCopyImage(ctx.cmd(), ctx.image(d.all[i]), ctx.layout(d.all[i]),
                               ctx.image(d.out[i]), ctx.layout(d.out[i]), 1, &region);
                region.dstOffset = {int32_t(width), 0, 0};
                vkCmdCopyImage(ctx.cmd(), ctx.image(d.floor[i]), ctx.layout(d.floor[i]),
                               ctx.image(d.out[i]), ctx.layout(d.out[i]), 1, &region);
            }
        });
    for (size_t i = 0; i < kVolumeImages; ++i) bb.put(names[i], data.out[i]);
    return names;
}

}  // namespace lpv
