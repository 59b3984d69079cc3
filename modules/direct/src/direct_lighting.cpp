#include "direct/direct_lighting.hpp"

#include <algorithm>

#include "engine/graph/node_context.hpp"
#include "engine/util/error.hpp"

namespace direct {

using eng::rg::Attachment;
using eng::rg::Binding;
using eng::rg::ImageHandle;
using eng::rg::ImageInfo;
using eng::rg::NodeBuilder;
using eng::rg::NodeContext;
using eng::rg::NodeKind;
using eng::rg::RenderGraph;

namespace {

bool is_srgb(VkFormat f) {
    return f == VK_FORMAT_R8G8B8A8_SRGB || f == VK_FORMAT_B8G8R8A8_SRGB;
}

eng::vk::SamplerDesc sampler_desc(VkFilter filter, const char* name) {
    eng::vk::SamplerDesc d;
    d.filter = filter;
    d.mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST;
    d.name = name;
    return d;
}

}  // namespace

DirectLightingModule::DirectLightingModule(eng::vk::Context& context)
    : point_(context, sampler_desc(VK_FILTER_NEAREST, "point clamp"))
    , linear_(context, sampler_desc(VK_FILTER_LINEAR, "linear clamp")) {
    eng::vk::register_embedded_shaders(embedded_shaders());
    eng::vk::SamplerDesc s = sampler_desc(VK_FILTER_LINEAR, "shadow compare");
    s.compare = true;
    s.compare_op = VK_COMPARE_OP_LESS_OR_EQUAL;
    s.address = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
    s.border = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
    shadow_ = eng::vk::Sampler(context, s);
}

void DirectLightingModule::register_nodes(eng::mod::Registry& registry) {
    using names::kAlbedo, names::kDepth, names::kDirect, names::kFrameHdr, names::kFrameLdr,
        names::kNormal, names::kShadowMap;
    registry.add_node({"direct.shadows",
                       {},
                       {kShadowMap},
                       [this](RenderGraph& g) { add_shadows(g); },
                       "cascaded shadow maps of the sun, one pass per cascade"});
    registry.add_node({"direct.gbuffer",
                       {},
                       {kAlbedo, kNormal, kDepth},
                       [this](RenderGraph& g) { add_gbuffer(g); },
                       "albedo, normal and depth"});
    registry.add_node({"direct.shade",
                       {kAlbedo, kNormal, kDepth, kShadowMap},
                       {kDirect},
                       [this](RenderGraph& g) { add_shade(g); },
                       "Blinn-Phong sunlight with filtered cascaded shadows"});
    registry.add_node({"direct.compose",
                       {kDirect},
                       {kFrameHdr},
                       [this](RenderGraph& g) { add_compose(g); },
                       "direct plus indirect light (when lighting.indirect is published)"});
    registry.add_node({"direct.tonemap",
                       {kFrameHdr},
                       {kFrameLdr},
                       [this](RenderGraph& g) { add_tonemap(g); },
                       "exposure and tone curve"});
    registry.add_variant({"direct",
                          "default",
                          {"direct.shadows", "direct.gbuffer", "direct.shade"},
                          "the paper's direct lighting: Blinn-Phong with cascaded shadow maps"});
    registry.add_variant({"output",
                          "tonemap",
                          {"direct.compose", "direct.tonemap"},
                          "compose HDR layers and tone-map into frame.ldr"});
}

void DirectLightingModule::set_frame(const FrameInputs& inputs) {
    if (!inputs.scene) eng::fail("direct lighting: set_frame() needs a scene");
    if (inputs.resolution.width == 0 || inputs.resolution.height == 0 ||
        inputs.resolution.width > 16384 || inputs.resolution.height > 16384) {
        eng::fail("direct lighting: resolution {}x{} is not usable (1 to 16384 per side)",
                  inputs.resolution.width, inputs.resolution.height);
    }
    if (const auto problem = eng::scene::light_problem(inputs.sun)) {
        eng::fail("direct lighting: {}", *problem);
    }
    frame_ = inputs;
    const glm::vec3 travel = glm::normalize(inputs.sun.direction);
    cascades_ = compute_cascades(inputs.camera, travel, inputs.scene->scene().bounds(), shadows);

    FrameUniforms u;
    u.view_proj = inputs.camera.view_proj;
    u.inv_view_proj = inputs.camera.inv_view_proj;
    u.camera_position = glm::vec4(inputs.camera.position, 1.0f);
    u.camera_forward = glm::vec4(inputs.camera.forward, 0.0f);
    u.to_sun = glm::vec4(-travel, 0.0f);
    u.sun_irradiance = glm::vec4(inputs.sun.color * inputs.sun.irradiance, 0.0f);
    u.shadow_params = glm::vec4(float(cascades_.size()), 1.0f / float(shadows.resolution),
                                shadows.normal_offset, shadows.pcf_radius);
    for (size_t i = 0; i < cascades_.size(); ++i) {
        u.cascade_far[i / 4][i % 4] = cascades_[i].far_depth;
        u.cascade_texel[i / 4][i % 4] = cascades_[i].texel_world;
        u.cascade_view_proj[i] = cascades_[i].view_proj;
    }
    u.resolution = glm::uvec4(inputs.resolution.width, inputs.resolution.height, 0, 0);
    u.tonemap = glm::vec4(tonemap.exposure, float(int(tonemap.op)), 0.0f, 0.0f);
    uniforms_ = u;
}

const eng::scene::GpuScene& DirectLightingModule::scene() const {
    if (!frame_.scene) eng::fail("direct lighting: build the graph after set_frame()");
    return *frame_.scene;
}

void DirectLightingModule::add_shadows(RenderGraph& graph) {
    const uint32_t count = static_cast<uint32_t>(cascades_.size());
    if (count == 0) eng::fail("direct.shadows: set_frame() was not called");
    ImageHandle map = graph.create_image(
        names::kShadowMap,
        ImageInfo::image_2d(kDepthFormat, shadows.resolution, shadows.resolution, count));
    struct Data {
        ImageHandle map;
    };
    const Data& data = graph.add_multipass_node<Data>(
        "direct.shadows", NodeKind::Graphics, count,
        [&](NodeBuilder& node, Data& d) {
            ImageHandle h = map;
            for (uint32_t i = 0; i < count; ++i) {
                Attachment layer = Attachment::cleared_depth(1.0f);
                layer.base_layer = i;
                layer.layer_count = 1;
                h = node.pass(i).depth(h, layer);
            }
            d.map = h;
        },
        // Captured by value: a later set_frame() must not reach this frame's record.
        [cascades = cascades_, bias = shadows, s = &scene()](const Data&, NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "direct/shadow.vert";
            desc.vertex_input = eng::scene::GpuScene::position_input();
            desc.depth_test = desc.depth_write = true;
            desc.depth_bias = true;
            for (uint32_t i = 0; i < ctx.pass_count(); ++i) {
                ctx.begin_pass(i);
                ctx.bind(ctx.graphics_pipeline(desc), {});
                vkCmdSetDepthBias(ctx.cmd(), bias.depth_bias_constant, 0.0f, bias.depth_bias_slope);
                ctx.push(cascades[i].view_proj);
                s->draw(ctx, [](const eng::scene::Draw&, const eng::scene::Material&) {});
                ctx.end_pass();
            }
        });
    graph.blackboard().put(names::kShadowMap, data.map);
}

namespace {

// Whether any material of the scene emits: only then do the G-buffer and the shading carry the
// emission (builds of their own, so that other scenes pay nothing).
bool has_emission(const eng::scene::Scene& scene) {
    return std::any_of(scene.materials.begin(), scene.materials.end(),
                       [](const eng::scene::Material& m) { return m.emissive != glm::vec3(0.0f); });
}

}  // namespace

void DirectLightingModule::add_gbuffer(RenderGraph& graph) {
    const VkExtent2D r = frame_.resolution;
    const bool emission = has_emission(scene().scene());
    struct Data {
        ImageHandle albedo, normal, depth, emission;
    };
    const Data& data = graph.add_graphics_node<Data>(
        "direct.gbuffer",
        [&](NodeBuilder& b, Data& d) {
            d.albedo =
                b.color(b.create_image(names::kAlbedo,
                                       ImageInfo::image_2d(kAlbedoFormat, r.width, r.height)),
                        Attachment::cleared());
            d.normal =
                b.color(b.create_image(names::kNormal,
                                       ImageInfo::image_2d(kNormalFormat, r.width, r.height)),
                        Attachment::cleared());
            if (emission) {
                d.emission =
                    b.color(b.create_image(names::kEmission,
                                           ImageInfo::image_2d(kHdrFormat, r.width, r.height)),
                            Attachment::cleared());
            }
            d.depth = b.depth(
                b.create_image(names::kDepth, ImageInfo::image_2d(kDepthFormat, r.width, r.height)),
                Attachment::cleared_depth(1.0f));
        },
        [u = uniforms_, scene = &scene(), emission](const Data&, NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "direct/gbuffer.vert";
            desc.fragment = emission ? "direct/gbuffer.emission.frag" : "direct/gbuffer.frag";
            desc.vertex_input = eng::scene::GpuScene::vertex_input();
            desc.depth_test = desc.depth_write = true;
            desc.depth_compare = VK_COMPARE_OP_LESS;
            const eng::scene::GpuScene& s = *scene;
            std::vector<Binding> bindings{{0, ctx.uniform(u)},
                                          Binding::texture(1, s.texture(-1), s.sampler())};
            if (emission) bindings.push_back(Binding::texture(2, s.texture(-1), s.sampler()));
            ctx.bind(ctx.graphics_pipeline(desc), bindings);
            s.draw(ctx, [&](const eng::scene::Draw&, const eng::scene::Material& m) {
                if (emission) {
                    ctx.push_bindings(
                        {Binding::texture(1, s.texture(m.base_color_texture), s.sampler()),
                         Binding::texture(2, s.texture(m.emissive_texture), s.sampler())});
                } else {
                    ctx.push_bindings(
                        {Binding::texture(1, s.texture(m.base_color_texture), s.sampler())});
                }
                // gbuffer.frag's push constants (std430: the emission at offset 32).
                struct {
                    glm::vec4 base_color;
                    float roughness, metallic, pad[2];
                    glm::vec4 emissive;
                } push{glm::vec4(glm::vec3(m.base_color) * (1.0f - m.transmission), m.base_color.a),
                       m.roughness,
                       m.metallic,  // what passes a translucent sheet is not reflected
                       {0.0f, 0.0f},
                       glm::vec4(m.emissive, 0.0f)};
                ctx.push(push);
            });
        });
    graph.blackboard().put(names::kAlbedo, data.albedo);
    graph.blackboard().put(names::kNormal, data.normal);
    graph.blackboard().put(names::kDepth, data.depth);
    if (emission) graph.blackboard().put(names::kEmission, data.emission);
}

void DirectLightingModule::add_shade(RenderGraph& graph) {
    const VkExtent2D r = frame_.resolution;
    struct Data {
        ImageHandle albedo, normal, depth, shadow, emission, out;
    };
    auto& bb = graph.blackboard();
    const bool emission = bb.has(names::kEmission);
    const Data& data = graph.add_compute_node<Data>(
        "direct.shade",
        [&](NodeBuilder& b, Data& d) {
            d.albedo = b.read(bb.image(names::kAlbedo));
            d.normal = b.read(bb.image(names::kNormal));
            d.depth = b.read(bb.image(names::kDepth));
            d.shadow = b.read(bb.image(names::kShadowMap));
            if (emission) d.emission = b.read(bb.image(names::kEmission));
            d.out = b.write(
                b.create_image(names::kDirect, ImageInfo::image_2d(kHdrFormat, r.width, r.height)));
        },
        [this, r, u = uniforms_, emission](const Data& d, NodeContext& ctx) {
            std::vector<Binding> bindings{{0, ctx.uniform(u)},
                                          {1, d.albedo, point_.handle()},
                                          {2, d.normal, point_.handle()},
                                          {3, d.depth, point_.handle()},
                                          {4, d.shadow, shadow_.handle()},
                                          {5, d.out}};
            if (emission) bindings.push_back({6, d.emission, point_.handle()});
            ctx.bind(
                ctx.compute_pipeline(emission ? "direct/shade.emission.comp" : "direct/shade.comp"),
                bindings);
            ctx.dispatch_threads(r.width, r.height);
        });
    bb.put(names::kDirect, data.out);
}

void DirectLightingModule::add_compose(RenderGraph& graph) {
    const VkExtent2D r = frame_.resolution;
    auto& bb = graph.blackboard();
    const bool indirect = bb.has(names::kIndirect);
    struct Data {
        ImageHandle direct, indirect, out;
    };
    const Data& data = graph.add_compute_node<Data>(
        "direct.compose",
        [&](NodeBuilder& b, Data& d) {
            d.direct = b.read(bb.image(names::kDirect));
            if (indirect) d.indirect = b.read(bb.image(names::kIndirect));
            d.out = b.write(b.create_image(names::kFrameHdr,
                                           ImageInfo::image_2d(kHdrFormat, r.width, r.height)));
        },
        [this, r, indirect](const Data& d, NodeContext& ctx) {
            if (indirect) {
                ctx.bind(
                    ctx.compute_pipeline("direct/compose.indirect.comp"),
                    {{0, d.direct, point_.handle()}, {1, d.indirect, point_.handle()}, {2, d.out}});
            } else {
                ctx.bind(ctx.compute_pipeline("direct/compose.comp"),
                         {{0, d.direct, point_.handle()}, {2, d.out}});
            }
            ctx.dispatch_threads(r.width, r.height);
        });
    bb.put(names::kFrameHdr, data.out);
}

void DirectLightingModule::add_tonemap(RenderGraph& graph) {
    const VkExtent2D r = frame_.resolution;
    auto& bb = graph.blackboard();
    struct Data {
        ImageHandle hdr, target;
    };
    const Data& data = graph.add_graphics_node<Data>(
        "direct.tonemap",
        [&](NodeBuilder& b, Data& d) {
            d.hdr = b.read(bb.image(names::kFrameHdr));
            const ImageHandle target =
                bb.has(names::kFrameTarget)
                    ? bb.image(names::kFrameTarget)
                    : b.create_image(names::kFrameLdr,
                                     ImageInfo::image_2d(kLdrFormat, r.width, r.height));
            d.target = b.color(target, Attachment::cleared());
        },
        [this, tm = tonemap](const Data& d, NodeContext& ctx) {
            eng::vk::GraphicsPipelineDesc desc;
            desc.vertex = "direct/fullscreen.vert";
            desc.fragment = "direct/tonemap.frag";
            // A target of the frame's own size reads each pixel's texel (nearest: exactly it, and
            // 0.85-0.96x of the node on lavapipe in three A/Bs: its bilinear path fetches four);
            // a target of another size gets the frame scaled bilinearly.
            const VkExtent3D from = ctx.info(d.hdr).extent, to = ctx.info(d.target).extent;
            const bool same_size = from.width == to.width && from.height == to.height;
            ctx.bind(ctx.graphics_pipeline(desc),
                     {{0, d.hdr, same_size ? point_.handle() : linear_.handle()}});
            struct {
                float exposure;
                int32_t op;
                int32_t encode_srgb;
            } push{tm.exposure, int32_t(tm.op), is_srgb(ctx.info(d.target).format) ? 0 : 1};
            ctx.push(push);
            ctx.draw(3);
        });
    bb.put(names::kFrameLdr, data.target);
}

}  // namespace direct
