#include "lpv_gpu_util.hpp"

#include <cmath>
#include <cstring>
#include <limits>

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
    vk::ImageDesc desc;
    desc.type = VK_IMAGE_TYPE_3D;
    desc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    desc.extent = {uint32_t(n), uint32_t(n), uint32_t(n)};
    desc.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
                 VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
                 VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    desc.layered_3d = true;
    desc.name = name;
    vk::Image image(context, desc);
    vk::upload_image(context, image, std::as_bytes(std::span(cells)),
                     VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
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

std::vector<glm::vec4> to_cells(const rg::ImageReadback& rb, size_t count) {
    std::vector<glm::vec4> out(count);
    std::memcpy(out.data(), rb.data(), count * sizeof(glm::vec4));
    return out;
}

}  // namespace

lpv::ShGrid run_propagation(vk::Context& context, vk::PipelineCache& pipelines,
                            lpv::LpvModule& module, mod::Registry& registry,
                            const std::string& variant, const RandomVolume& v) {
    const int n = v.injected.n;
    module.settings.cascades = 1;
    module.settings.grid = uint32_t(n);
    module.settings.format = lpv::VolumeFormat::Float32;
    lpv::FrameInputs frame;
    frame.cascades = {lpv::CascadeGrid{v.injected.origin, v.injected.cell_size, uint32_t(n)}};
    module.set_frame(frame);

    const auto channels = v.injected.channels();
    std::vector<vk::Image> inputs;
    for (int c = 0; c < 4; ++c) {
        inputs.push_back(upload_volume(context, *channels[size_t(c)], n,
                                       std::string("test injected ") + "rgbm"[c]));
    }
    vk::Image gv = upload_volume(context, v.gv.coverage, n, "test gv");

    rg::RenderGraph graph;
    auto& bb = graph.blackboard();
    for (int c = 0; c < 4; ++c) {
        bb.put(lpv::names::kInjected[c],
               import_volume(graph, inputs[size_t(c)], lpv::names::kInjected[c]));
    }
    bb.put(lpv::names::kGv, import_volume(graph, gv, "gv"));
    registry.build_node(graph, "lpv.propagate." + variant);
    std::vector<std::unique_ptr<rg::ImageReadback>> readbacks;
    for (int c = 0; c < 4; ++c) {
        const rg::ImageHandle h = bb.image(lpv::names::kAccum[c]);
        readbacks.push_back(std::make_unique<rg::ImageReadback>(
            context, graph.resource(h.index).image, std::string("accum ") + "rgbm"[c]));
        readbacks.back()->add_to(graph, h);
    }
    rg::GraphExecutor executor(context, pipelines);
    executor.run(graph.compile());
    lpv::ShGrid out(n, v.injected.cell_size, v.injected.origin);
    const auto out_channels = out.channels();
    for (int c = 0; c < 4; ++c) {
        *out_channels[size_t(c)] = to_cells(*readbacks[size_t(c)], out.cell_count());
    }
    return out;
}

double relative_error(const lpv::ShGrid& a, const lpv::ShGrid& b) {
    double max_diff = 0, max_ref = 0;
    const auto pa = a.channels();
    const auto pb = b.channels();
    for (size_t c = 0; c < pa.size(); ++c) {
        if (pa[c]->size() != pb[c]->size()) return std::numeric_limits<double>::infinity();
        for (size_t i = 0; i < pa[c]->size(); ++i) {
            for (int k = 0; k < 4; ++k) {
                const double x = (*pa[c])[i][k], y = (*pb[c])[i][k];
                // A NaN or an infinity anywhere is a mismatch, never a small error: std::max
                // would drop a NaN.
                if (!std::isfinite(x) || !std::isfinite(y)) {
                    return std::numeric_limits<double>::infinity();
                }
                max_diff = std::max(max_diff, std::abs(x - y));
                max_ref = std::max(max_ref, std::abs(y));
            }
        }
    }
    return max_ref > 0 ? max_diff / max_ref : max_diff;
}

double coefficient_error(const lpv::ShGrid& a, const lpv::ShGrid& b, double atol, double rtol) {
    double worst = 0;
    const auto pa = a.channels();
    const auto pb = b.channels();
    for (size_t c = 0; c < pa.size(); ++c) {
        if (pa[c]->size() != pb[c]->size()) return std::numeric_limits<double>::infinity();
        for (size_t i = 0; i < pa[c]->size(); ++i) {
            for (int k = 0; k < 4; ++k) {
                const double x = (*pa[c])[i][k], y = (*pb[c])[i][k];
                if (!std::isfinite(x) || !std::isfinite(y)) {
                    return std::numeric_limits<double>::infinity();
                }
                worst = std::max(worst, std::abs(x - y) / (atol + rtol * std::abs(y)));
            }
        }
    }
    return worst;
}

double largest_coefficient(const lpv::ShGrid& g) {
    double m = 0;
    for (const auto* ch : g.channels())
        for (const glm::vec4& v : *ch)
            for (int k = 0; k < 4; ++k) m = std::max(m, double(std::abs(v[k])));
    return m;
}

}  // namespace eng::test
