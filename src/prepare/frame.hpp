// Private to src/prepare: the frame both normalizations map onto [-1, 1] (pmtok's and, for
// Engine::reference, the reference's own rounding of the same formula).
#pragma once

#include <algorithm>

#include "pmtok/prepare.hpp"

namespace pmtok {

struct NormalizationFrame {
    Vec3 center;
    double extent = 0;  // the largest side of the bounds
};

inline NormalizationFrame normalization_frame(const Bounds& b) {
    NormalizationFrame f;
    for (int a = 0; a < 3; ++a) {
        f.center[a] = (b.min[a] + b.max[a]) / 2;
        f.extent = std::max(f.extent, b.max[a] - b.min[a]);
    }
    return f;
}

}  // namespace pmtok
