// A host of the installed lpv package: the GI module's requirements before any device and every
// embedded shader of the GI and direct modules turned into a VkShaderModule on a
// device made from the package alone (tests/package). Exits 0 when all of that works with zero
// validation errors; prints what failed otherwise.
#include <cstdio>
#include <exception>

#include "direct/direct_lighting.hpp"
#include "engine/vk/context.hpp"
#include "engine/vk/shaders.hpp"
#include "lpv/lpv_module.hpp"

#ifdef GLM_FORCE_DEPTH_ZERO_TO_ONE
#error "the lpv package must not define GLM options for its host"
#endif

int main() {
    try {
        // Readable before a device exists.
        const eng::vk::DeviceRequirements needs = lpv::device_requirements();
        std::printf("lpv::gi needs %zu device features and %zu extensions\n", needs.features.size(),
                    needs.extensions.size());

        eng::vk::ContextDesc desc;
        desc.app_name = "lpv host check";
        desc.requirements = needs;
        desc.validation = true;  // VK_LAYER_KHRONOS_validation; its errors fail the check
        eng::vk::Context context(desc);
        std::printf("device: %s\n", context.info().name.c_str());
        // The modules register their embedded SPIR-V when created.
        lpv::LpvModule gi(context);
        direct::DirectLightingModule direct(context);
        eng::vk::ShaderLibrary shaders(context);
        size_t loaded = 0;
        for (const auto& set : {lpv::embedded_shaders(), direct::embedded_shaders()}) {
            for (const eng::vk::EmbeddedShader& s : set) {
                const eng::vk::ShaderModule& m = shaders.get(s.name);
                if (m.module == VK_NULL_HANDLE || m.origin != "embedded") {
                    std::printf("error: %s did not load from the library\n", m.name.c_str());
                    return 1;
                }
                ++loaded;
            }
        }
        std::printf("%zu embedded shaders loaded; validation errors: %u\n", loaded,
                    context.validation().errors());
        return loaded > 0 && context.validation().errors() == 0 ? 0 : 1;
    } catch (const std::exception& e) {
        std::printf("error: %s\n", e.what());
        return 1;
    }
}
