#pragma once
// Image montages with captions, for the paper's figures 3 and 4.
#include <string>
#include <vector>

#include "engine/image/image.hpp"

namespace bench {

struct Panel {
    std::string caption;
    eng::img::Image image;  // tone-mapped to [0, 1] (linear)
};

// Panels side by side in `columns`, each with its caption drawn above it.
eng::img::Image montage(const std::vector<Panel>& panels, int columns);

}  // namespace bench
