// A tiny portable random stream: the same numbers on every platform and standard library (std's
// distributions are not portable), seeded from a few integers so results never depend on the order
// in which inputs are processed.
#pragma once

#include <cstdint>

#include "util/fp.hpp"

namespace pmtok {

// splitmix64's finalizer: tiny and well mixed.
inline uint64_t mix64(uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

struct RandomStream {
    uint64_t state;
    // The stream of draw `variant` of input `key` under `seed`.
    static RandomStream of(uint64_t seed, uint64_t key, uint32_t variant) {
        return {mix64(mix64(seed) ^ key) ^ mix64(variant)};
    }
    uint64_t next() { return mix64(state++); }
    // Uniform in [lo, hi): 53 random bits scaled. The product is rounded before it is added
    // (util/fp.hpp), so no build fuses them differently.
    double uniform(double lo, double hi) { return lo + fp::rounded((hi - lo) * double(next() >> 11) * 0x1.0p-53); }
};

}  // namespace pmtok
