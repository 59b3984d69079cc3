// The CPU maths of the installed lpv package alone (lpv::gi_core, which needs no engine and no
// Vulkan): one VPL's light survives a propagation step in open space (tests/package).
#include <cmath>
#include <cstdio>
#include <exception>
#include <span>

#include "lpv/cpu_reference.hpp"

int main() {
    try {
        lpv::ShGrid grid(8, 1.0f, glm::vec3(0.0f));
        const lpv::Vpl vpl{glm::vec3(4.2f, 4.3f, 4.4f), glm::vec3(0, 0, 1), glm::vec3(1.0f)};
        lpv::inject_vpls(grid, std::span(&vpl, 1));
        const lpv::ShGrid after = lpv::propagate(grid, lpv::GvGrid(), 1, false);
        double sum = 0;
        for (const glm::vec4& c : after.r) sum += std::abs(c.x);
        std::printf("CPU propagation: %g\n", sum);
        return sum > 0 && std::isfinite(sum) ? 0 : 1;
    } catch (const std::exception& e) {
        std::printf("error: %s\n", e.what());
        return 1;
    }
}
