#include "lpv_gpu_util.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "engine/frame/gbuffer.hpp"
#include "engine/image/image.hpp"
#include "engine/scene/builtin.hpp"
#include "engine/vk/transfer.hpp"

namespace eng::test {

RandomVolume random_volume(int n, uint32_t seed, int vpls, int surfels) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> pos(0.0f, float(n));
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::uniform_real_distribution<float> flux(0.0f, 1.0f);
    auto direction = [&] {
        for (;;) {
            glm::vec3 d(unit(rng), unit(rng), unit(rng));
            const float l = glm::length(d);
            if (l > 0.1f && l <= 1.0f) return d / l;
        }
    };
    RandomVolume v{lpv::ShGrid(n, 1.0f, glm::vec3(0.0f)), lpv::GvGrid(n, 1.0f, glm::vec3(0.0f))};
    std::vector<lpv::Vpl> list;
    for (int i = 0; i < vpls; ++i) {
        list.push_back(
            {{pos(rng), pos(rng), pos(rng)}, direction(), {flux(rng), flux(rng), flux(rng)}});
    }
    lpv::inject_vpls(v.injected, list);
    std::vector<lpv::Surfel> blockers;
    for (int i = 0; i < surfels; ++i)
        blockers.push_back({{pos(rng), pos(rng), pos(rng)}, direction(), flux(rng)});
    lpv::inject_geometry(v.gv, blockers);
    return v;
}

vk::Image upload_volume(vk::Context& context, const std::vector<glm::vec4>& cells, int n,
                        const std::string& name) {
    return upload_volume(context, std::vector<const std::vector<glm::vec4>*>{&cells}, n,
                         lpv::VolumeFormat::Float32, name);
}

vk::Image upload_volume(vk::Context& context,
                        const std::vector<const std::vector<glm::vec4>*>& cascades, int n,
                        lpv::VolumeFormat format, const std::string& name) {
    const bool half = format == lpv::VolumeFormat::Float16;
    const int count = int(cascades.size());
    vk::ImageDesc desc;
    desc.type = VK_IMAGE_TYPE_3D;
    desc.format = half ? VK_FORMAT_R16G16B16A16_SFLOAT : VK_FORMAT_R32G32B32A32_SFLOAT;
    desc.extent = {uint32_t(n * count), uint32_t(n), uint32_t(n)};
    desc.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                 VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                 VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    desc.layered_3d = true;
    desc.name = name;
    vk::Image image(context, desc);
    // The cascades side by side along X: texel (c n + x, y, z) is cascade c's cell (x, y, z).
    const size_t texels = size_t(n) * count * n * n;
    std::vector<float> f32(half ? 0 : texels * 4);
    std::vector<uint16_t> f16(half ? texels * 4 : 0);
    for (int c = 0; c < count; ++c) {
        for (int z = 0; z < n; ++z)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const glm::vec4 v = (*cascades[size_t(c)])[size_t(x + n * (y + n * z))];
                    const size_t t = size_t(c * n + x) + size_t(n) * count * (y + size_t(n) * z);
                    for (int k = 0; k < 4; ++k) {
                        if (half) {
                            f16[t * 4 + k] = img::float_to_half(v[k]);
                        } else {
                            f32[t * 4 + k] = v[k];
                        }
                    }
                }
    }
    const auto bytes = half ? std::as_bytes(std::span(f16)) : std::as_bytes(std::span(f32));
    vk::upload_image(context, image, bytes, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    return image;
}

namespace {

rg::ImageHandle import_volume(rg::RenderGraph& graph, const vk::Image& image, const char* name) {
    rg::ImportedImage imp;
    imp.image = image.handle();
    imp.view = image.view();
    imp.layered_view = image.layered_view();
    const auto& d = image.desc();
    imp.info =
        rg::ImageInfo::image_3d(d.format, d.extent.width, d.extent.height, d.extent.depth, true);
    imp.initial = {VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, VK_PIPELINE_STAGE_2_NONE,
                   VK_ACCESS_2_NONE};
    return graph.import_image(name, imp);
}

// Cascade c of a readback of (n * count) x n x n texels, f32 or f16.
std::vector<glm::vec4> cascade_cells(const rg::ImageReadback& rb, int n, int count, int c,
                                     bool half) {
    std::vector<glm::vec4> out(size_t(n) * n * n);
    const auto* f32 = static_cast<const float*>(rb.data());
    const auto* f16 = static_cast<const uint16_t*>(rb.data());
    for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const size_t t = size_t(c * n + x) + size_t(n) * count * (y + size_t(n) * z);
                glm::vec4& v = out[size_t(x + n * (y + n * z))];
                for (int k = 0; k < 4; ++k)
                    v[k] = half ? img::half_to_float(f16[t * 4 + k]) : f32[t * 4 + k];
            }
    return out;
}

}  // namespace

lpv::ShGrid run_propagation(vk::Context& context, vk::PipelineCache& pipelines,
                            lpv::LpvModule& module, mod::Registry& registry,
                            const std::string& variant, const RandomVolume& v) {
    module.settings.format = lpv::VolumeFormat::Float32;
    return run_propagation(context, pipelines, module, registry, variant,
                           std::vector<RandomVolume>{v})[0];
}

std::vector<lpv::ShGrid> run_propagation(vk::Context& context, vk::PipelineCache& pipelines,
                                         lpv::LpvModule& module, mod::Registry& registry,
                                         const std::string& variant,
                                         const std::vector<RandomVolume>& cascades) {
    const int n = cascades.at(0).injected.n, count = int(cascades.size());
    const bool half = module.settings.format == lpv::VolumeFormat::Float16;
    module.settings.cascades = uint32_t(count);
    module.settings.grid = uint32_t(n);
    lpv::FrameInputs frame;
    for (const RandomVolume& v : cascades) {
        frame.cascades.push_back(
            lpv::CascadeGrid{v.injected.origin, v.injected.cell_size, uint32_t(n)});
    }
    module.set_frame(frame);

    std::vector<vk::Image> inputs;
    for (int ch = 0; ch < 4; ++ch) {
        std::vector<const std::vector<glm::vec4>*> per_cascade;
        for (const RandomVolume& v : cascades)
            per_cascade.push_back(v.injected.channels()[size_t(ch)]);
        inputs.push_back(upload_volume(context, per_cascade, n, module.settings.format,
                                       std::string("test injected ") + "rgbm"[ch]));
    }
    std::vector<const std::vector<glm::vec4>*> gvs;
    for (const RandomVolume& v : cascades) gvs.push_back(&v.gv.coverage);
    vk::Image gv = upload_volume(context, gvs, n, module.settings.format, "test gv");

    rg::RenderGraph graph;
    auto& bb = graph.blackboard();
    for (int ch = 0; ch < 4; ++ch) {
        const std::string& name = module.names().injected[size_t(ch)];
        bb.put(name, import_volume(graph, inputs[size_t(ch)], name.c_str()));
    }
    bb.put(module.names().gv, import_volume(graph, gv, "gv"));
    registry.build_node(graph, "lpv.propagate." + variant);
    std::vector<std::unique_ptr<rg::ImageReadback>> readbacks;
    for (int ch = 0; ch < 4; ++ch) {
        const rg::ImageHandle h = bb.image(module.names().accum[size_t(ch)]);
        readbacks.push_back(std::make_unique<rg::ImageReadback>(
            context, graph.resource(h.index).image, std::string("accum ") + "rgbm"[ch]));
        readbacks.back()->add_to(graph, h);
    }
    rg::GraphExecutor executor(context, pipelines);
    executor.run(graph.compile());
    std::vector<lpv::ShGrid> out;
    for (int c = 0; c < count; ++c) {
        const lpv::ShGrid& ref = cascades[size_t(c)].injected;
        lpv::ShGrid g(n, ref.cell_size, ref.origin);
        const auto channels = g.channels();
        for (int ch = 0; ch < 4; ++ch) {
            *channels[size_t(ch)] = cascade_cells(*readbacks[size_t(ch)], n, count, c, half);
        }
        out.push_back(std::move(g));
    }
    return out;
}

namespace {

// Calls f(x, y) for every pair of coefficients of a and b (all channels, all cells, all four
// SH terms). False when the grids differ in shape or a coefficient is NaN or infinite: a
// mismatch, never a small error (std::max would drop a NaN).
template <typename F>
bool for_each_coefficient_pair(const lpv::ShGrid& a, const lpv::ShGrid& b, F f) {
    const auto pa = a.channels();
    const auto pb = b.channels();
    for (size_t c = 0; c < pa.size(); ++c) {
        if (pa[c]->size() != pb[c]->size()) return false;
        for (size_t i = 0; i < pa[c]->size(); ++i) {
            for (int k = 0; k < 4; ++k) {
                const double x = (*pa[c])[i][k], y = (*pb[c])[i][k];
                if (!std::isfinite(x) || !std::isfinite(y)) return false;
                f(x, y);
            }
        }
    }
    return true;
}

}  // namespace

double relative_error(const lpv::ShGrid& a, const lpv::ShGrid& b) {
    double max_diff = 0, max_ref = 0;
    const bool comparable = for_each_coefficient_pair(a, b, [&](double x, double y) {
        max_diff = std::max(max_diff, std::abs(x - y));
        max_ref = std::max(max_ref, std::abs(y));
    });
    if (!comparable) return std::numeric_limits<double>::infinity();
    return max_ref > 0 ? max_diff / max_ref : max_diff;
}

double coefficient_error(const lpv::ShGrid& a, const lpv::ShGrid& b, double atol, double rtol) {
    double worst = 0;
    const bool comparable = for_each_coefficient_pair(a, b, [&](double x, double y) {
        worst = std::max(worst, std::abs(x - y) / (atol + rtol * std::abs(y)));
    });
    return comparable ? worst : std::numeric_limits<double>::infinity();
}

double largest_coefficient(const lpv::ShGrid& g) {
    double m = 0;
    for (const auto* ch : g.channels())
        for (const glm::vec4& v : *ch)
            for (int k = 0; k < 4; ++k) m = std::max(m, double(std::abs(v[k])));
    return m;
}

void add_quad(scene::Scene& s, const std::array<glm::vec3, 4>& corners, glm::vec3 normal,
              uint32_t material) {
    const uint32_t base = uint32_t(s.vertices.size());
    for (const glm::vec3& p : corners) s.vertices.push_back({p, normal});
    const uint32_t first = uint32_t(s.indices.size());
    for (uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) s.indices.push_back(base + i);
    s.draws.push_back({first, 6, material, uint32_t(s.meshes.size())});
    s.meshes.push_back({"quad", 1});
}

CornellRegistry::CornellRegistry(vk::Context& c)
    : context(c)
    , cornell(scene::cornell_box())
    , gpu(c, cornell)
    , registry(&c)
    , direct(registry.add<direct::DirectLightingModule>(c))
    , gi(registry.add<lpv::LpvModule>(c))
    , camera(scene::camera_matrices(cornell.cameras.at(0), 1.0f)) {
    inputs.scene = &gpu;
    inputs.camera = camera;
    inputs.sun = cornell.lights.at(0);
    inputs.resolution = size;
}

void CornellRegistry::run(vk::PipelineCache& pipelines,
                          const std::function<void(rg::RenderGraph&)>& stages) {
    rg::RenderGraph graph;
    direct.set_frame({&gpu, camera, cornell.lights.at(0), size});
    registry.build_node(graph, "direct.gbuffer");
    gi.set_frame(inputs);
    stages(graph);
    graph.mark_output(graph.blackboard().image(eng::frame::kIndirect));
    rg::GraphExecutor executor(context, pipelines);
    executor.run(graph.compile());
    executor.wait_idle();
}

}  // namespace eng::test
