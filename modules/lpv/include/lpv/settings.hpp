#pragma once
// Settings of the LPV global illumination. Defaults are the paper's: 4 cascades of 32^3, 64^2
// VPLs per RSM cascade, 8 propagations.
#include <cstdint>
#include <string>
#include <vector>

namespace lpv {

enum class VolumeFormat { Float16, Float32 };

struct Settings {
    uint32_t cascades = 4;
    uint32_t grid = 32;  // cells per axis of every cascade
    uint32_t propagations = 8;
    uint32_t rsm_size = 64;  // VPLs per axis per cascade (RSM tile size)
    float cell_size = 0.0f;  // finest cascade's cell (metres); 0: from the scene's size
    float intensity = 1.0f;  // scales the indirect light (1 = physically based units)
    bool damping = true;     // light-bleeding damping at resolve
    bool occlusion = true;   // geometry volume blocks propagation
    bool camera_gv = true;   // the camera's G-buffer also fills the geometry volume
    VolumeFormat format = VolumeFormat::Float16;
    bool integer_atomics = false;  // compute paths: force the fixed-point path
    // compute-scatter without atomics: each source writes its 6 contributions into slots of its
    // own, a second pass sums each cell's 6 incoming slots.
    bool scatter_slots = false;
    // Fixed point: the most flux one cascade can hold; 0: what the sun can put into its RSM.
    float max_flux = 0.0f;
    std::string variant = "compute-gather";
};

// The four propagation variants, as registered node sets of the stage "gi".
const std::vector<std::string>& variant_names();

// Throws eng::Error naming the setting and the valid range.
void validate(const Settings& settings);

}  // namespace lpv
