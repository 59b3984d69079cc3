// lpv.resolve: indirect diffuse light from the accumulated volumes at every pixel of the
// G-buffer (see shaders/lpv/resolve.comp). Reads the G-buffer under the instance's bindings
// (checked against the frame contract, engine/frame/gbuffer.hpp); writes the indirect layer
// (lighting.indirect by default), which direct.compose adds.
#include <optional>

#include "engine/frame/gbuffer.hpp"
#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"
#include "frame.hpp"
#include "volumes.hpp"

namespace lpv {

using eng::rg::ImageHandle;

void LpvModule::add_resolve(eng::rg::RenderGraph& graph, const FramePtr& f) {
    auto& bb = graph.blackboard();
    const VkExtent2D r = f->resolution;
    const std::string node = f->names("resolve");
    const Bindings& io = f->bindings;
    if (r.width == 0 || r.height == 0) {
        eng::fail(
            "{}: the frame's resolution is {}x{}; give FrameInputs::resolution (the "
            "G-buffer's size)",
            node, r.width, r.height);
    }
    eng::frame::check_gbuffer_image(graph, io.albedo, eng::frame::kAlbedoFormat, r, node);
    eng::frame::check_gbuffer_image(graph, io.normal, eng::frame::kNormalFormat, r, node);
    eng::frame::check_gbuffer_image(graph, io.depth, eng::frame::kDepthFormat, r, node);
    // A host's own target, imported and put under the binding, is written in place; anything
    // else already there is another instance's output.
    std::optional<ImageHandle> target;
    if (bb.has(io.indirect)) {
        const ImageHandle h = bb.image(io.indirect);
        if (graph.resource(h.index).lifetime != eng::rg::Lifetime::Imported) {
            eng::fail(
                "{}: '{}' is already on the blackboard (another GI instance's output?); "
                "give each instance its own Bindings::indirect",
                node, io.indirect);
        }
        eng::frame::check_gbuffer_image(graph, io.indirect, eng::frame::kHdrFormat, r, node);
        target = h;
    }
    struct Data {
        ImageHandle albedo, normal, depth, acc[kVolumeImages], gv, gv_offset, out;
        ImageHandle half_samples;            // Resolve::Half: pass 0 writes, pass 1 reads
        eng::rg::BufferHandle packed;        // Resolve::Half, `packed`: pass 1 writes, 2 copies
        ImageHandle sky;                     // Settings::sky_light
        ImageHandle bounces[kVolumeImages];  // Settings::bounces > 1
    };
    const bool half = f->settings.resolve == Resolve::Half, sky = f->settings.sky_light;
    const bool bounces = f->settings.bounces > 1, floor = f->settings.floor_volumes;
    // At half resolution the upsampling writes its pixels two at a time into a buffer that a
    // third pass copies into the indirect layer (resolve_upsample.comp, LPV_UPSAMPLE_PACKED),
    // where the target can be a copy's destination: always our own; a host's imported target
    // only if it says it was created with VK_IMAGE_USAGE_TRANSFER_DST_BIT (else the upsampling
    // stores into it pixel by pixel: the same values to an f16 rounding, which packHalf2x16
    // and lavapipe's image stores do differently).
    const auto& imported = target ? graph.resource(target->index).imported_image
                                  : std::optional<eng::rg::ImportedImage>{};
    const bool packed =
        half && (!target || (imported && (imported->usage & VK_IMAGE_USAGE_TRANSFER_DST_BIT)));
    // Rows of 2 * (half width) pixels of 8 bytes (an odd width's last column is padding).
    const uint32_t packed_width = 2 * ((r.width + 1) / 2), packed_height = 2 * ((r.height + 1) / 2);
    if (sky && !bb.has(f->names.sky)) {
        eng::fail(
            "{}: the sky light is on but '{}' is not on the blackboard; build the stage "
            "'{}.sky' (variant 'on') before the resolve",
            node, f->names.sky, instance_.stage);
    }
    if (floor && !bb.has(f->names.floor[0])) {
        eng::fail(
            "{}: Settings::floor_volumes is on but '{}' is not on the blackboard; build the "
            "injection and propagation stages (which build them) before the resolve, or turn "
            "floor_volumes off",
            node, f->names.floor[0]);
    }
    // The light the resolve reads: the accumulation, or with the floors' volumes both side by
    // side (add_floor_combine).
    const std::array<std::string, kVolumeImages> light =
        floor ? add_floor_combine(graph, f) : f->names.accum;
    const Data& data = graph.add_multipass_node<Data>(
        node, eng::rg::NodeKind::Compute,
        packed ? 3
        : half ? 2
               : 1,
        [&](eng::rg::NodeBuilder& node_builder, Data& d) {
            eng::rg::NodeBuilder b = node_builder.pass(0);
            d.normal = b.read(bb.image(io.normal));
            d.depth = b.read(bb.image(io.depth));
            for (int i = 0; i < kVolumeImages; ++i) d.acc[i] = b.read(bb.image(light[size_t(i)]));
            d.gv = b.read(bb.image(f->names.gv));
            d.gv_offset = b.read(bb.image(f->names.gv_offset));
            if (sky) d.sky = b.read(bb.image(f->names.sky));
            if (bounces) {
                for (int i = 0; i < kVolumeImages; ++i) {
                    d.bounces[i] = b.read(bb.image(f->names.bounces[size_t(i)]));
                }
            }

            if (half) {
                const uint32_t w = (r.width + 1) / 2, h = (r.height + 1) / 2;
                d.half_samples = b.write(b.create_image(
                    f->names("resolve.half"),
                    eng::rg::ImageInfo::image_2d(VK_FORMAT_R32G32B32A32_UINT, w, h)));
                b = node_builder.pass(1);
                b.read(d.normal);
                b.read(d.depth);
                b.read(d.half_samples, eng::rg::Usage::StorageRead);
            }
            d.albedo = b.read(bb.image(io.albedo));
            // Sampled as well: what a compose does with it, and an image needs a usage that
            // allows a view (a copy's destination alone does not).
            eng::rg::ImageInfo info =
                eng::rg::ImageInfo::image_2d(eng::frame::kHdrFormat, r.width, r.height);
            info.extra_usage = VK_IMAGE_USAGE_SAMPLED_BIT;
            ImageHandle out = target ? *target : b.create_image(io.indirect, info);
            if (packed) {
                d.packed = b.write(b.create_buffer(
                    f->names("resolve.packed"),
                    eng::rg::BufferInfo{VkDeviceSize(packed_width) * packed_height * 8, 0}));
                b = node_builder.pass(2);
                b.read(d.packed, eng::rg::Usage::TransferSrc);
                d.out = b.write(out, eng::rg::Usage::TransferDst);
            } else {
                d.out = b.write(out);
            }
        },
        [this, f, r, half, sky, bounces, floor, packed, packed_width, packed_height](
            const Data& d, eng::rg::NodeContext& ctx) {
            const auto uniforms = ctx.uniform(f->uniforms);
            // Damping, the sky light, the bounces and the floors' volumes are builds of their
            // own (resolve.comp says why).
            const std::string shader = std::string("lpv/resolve") + (half ? ".half" : "") +
                                       (sky ? ".sky" : "") + (bounces ? ".bounces" : "") +
                                       (f->settings.damping ? ".damping" : "") +
                                       (floor ? ".floor" : "") + ".comp";
            const VkSampler point = point_.handle(), linear = linear_.handle();
            // The volumes' pass: at every pixel, or at one of every 2x2 block into the samples.
            std::vector<eng::rg::Binding> volumes{
                {0, uniforms},         {2, d.normal, point},
                {3, d.depth, point},   {4, d.acc[0], linear},
                {5, d.acc[1], linear}, {6, d.acc[2], linear},
                {7, d.acc[3], linear}, {8, half ? d.half_samples : d.out},
                {14, d.gv, point},     {15, d.gv_offset, point}};
            if (!half) volumes.push_back({1, d.albedo, point});
            if (sky) volumes.push_back({9, d.sky, linear});
            if (bounces) {
                for (uint32_t i = 0; i < kVolumeImages; ++i) {
                    volumes.push_back({10 + i, d.bounces[i], linear});
                }
            }

            const std::vector<eng::rg::Binding> upsample = upsample_bindings(
                uniforms, point, d.albedo, d.normal, d.depth, d.half_samples,
                packed ? eng::rg::Binding{8, d.packed} : eng::rg::Binding{8, d.out});
            record_at_resolution(
                ctx, r, half, shader, volumes,
                {packed ? "lpv/resolve_upsample.packed.comp" : "lpv/resolve_upsample.comp",
                 upsample});
            if (!packed) return;
            ctx.begin_pass(2);
            VkBufferImageCopy region{};
            region.bufferRowLength = packed_width;
            region.bufferImageHeight = packed_height;
            region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
            region.imageExtent = {r.width, r.height, 1};
            vkCmdCopyBufferToImage(ctx.cmd(), ctx.buffer(d.packed), ctx.image(d.out),
                                   ctx.layout(d.out), 1, &region);
            ctx.end_pass();
        });
    bb.put(io.indirect, data.out);
}

}  // namespace lpv
