#pragma once
// Helpers for LPV tests on the device: random volumes made with the CPU reference, uploads of
// CPU grids into images the propagation nodes read, readbacks of what they wrote.
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <array>
#include <functional>

#include "direct/direct_lighting.hpp"
#include "engine/graph/executor.hpp"
#include "engine/graph/readback.hpp"
#include "engine/module/registry.hpp"
#include "engine/scene/gpu_scene.hpp"
#include "engine/scene/scene.hpp"
#include "lpv/cpu_reference.hpp"
#include "lpv/lpv_module.hpp"

namespace eng::test {

// Random VPLs and surfels injected by the CPU reference into one n^3 cascade at the origin.
struct RandomVolume {
    lpv::ShGrid injected;
    lpv::GvGrid gv;
};
RandomVolume random_volume(int n, uint32_t seed, int vpls = 3000, int surfels = 3000);

// An RGBA32F layered 3D image holding a CPU grid channel, usable by every variant.
vk::Image upload_volume(vk::Context& context, const std::vector<glm::vec4>& cells, int n,
                        const std::string& name);
// The same for several cascades side by side along X, in the volume format the module uses.
vk::Image upload_volume(vk::Context& context,
                        const std::vector<const std::vector<glm::vec4>*>& cascades, int n,
                        lpv::VolumeFormat format, const std::string& name);

// Runs one propagation node of `module` (set up for one f32 cascade) on volumes uploaded from
// `v`, and returns the accumulated grid.
lpv::ShGrid run_propagation(vk::Context& context, vk::PipelineCache& pipelines,
                            lpv::LpvModule& module, mod::Registry& registry,
                            const std::string& variant, const RandomVolume& v);
// The same with one cascade per volume, in module.settings.format; the accumulated grid of each.
std::vector<lpv::ShGrid> run_propagation(vk::Context& context, vk::PipelineCache& pipelines,
                                         lpv::LpvModule& module, mod::Registry& registry,
                                         const std::string& variant,
                                         const std::vector<RandomVolume>& cascades);

// max |a - b| over all coefficients (R, G, B, mask), divided by max |b| (the reference's
// largest coefficient); infinite if either has a non-finite value or the shapes differ.
double relative_error(const lpv::ShGrid& a, const lpv::ShGrid& b);

// The worst, over all coefficients, of |a - b| / (atol + rtol |b|): at most 1 when every
// coefficient is within its absolute-plus-relative tolerance, dim cells included; infinite if
// either has a non-finite value or the shapes differ.
double coefficient_error(const lpv::ShGrid& a, const lpv::ShGrid& b, double atol, double rtol);

double largest_coefficient(const lpv::ShGrid& g);

// Appends a quad (its own mesh and draw; corners counter-clockwise seen from its normal's side).
void add_quad(scene::Scene& s, const std::array<glm::vec3, 4>& corners, glm::vec3 normal,
              uint32_t material);

// The Cornell box at 32 x 32 through a registry: the direct module's G-buffer, then GI stages
// that `stages` builds by name after set_frame(inputs), run once.
struct CornellRegistry {
    explicit CornellRegistry(vk::Context& context);
    void run(vk::PipelineCache& pipelines, const std::function<void(rg::RenderGraph&)>& stages);

    vk::Context& context;
    scene::Scene cornell;
    scene::GpuScene gpu;
    mod::Registry registry;
    direct::DirectLightingModule& direct;
    lpv::LpvModule& gi;
    scene::CameraMatrices camera;
    lpv::FrameInputs inputs;
    VkExtent2D size{32, 32};
};

}  // namespace eng::test
