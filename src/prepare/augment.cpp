#include "pmtok/prepare.hpp"
#include "util/fp.hpp"

namespace pmtok {
namespace {

// splitmix64: tiny, well mixed, and identical everywhere (std distributions are not portable).
uint64_t mix(uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

struct Stream {
    uint64_t state;
    uint64_t next() { return mix(state++); }
    // Products rounded before they are added (util/fp.hpp), so no build fuses them differently.
    double uniform(double lo, double hi) { return lo + fp::rounded((hi - lo) * double(next() >> 11) * 0x1.0p-53); }
};

}  // namespace

Augmentation random_augmentation(uint64_t seed, uint64_t key, uint32_t variant) {
    Augmentation a;
    if (variant == 0) return a;
    Stream rng{mix(mix(seed) ^ key) ^ mix(variant)};
    a.quarter_turns = int(rng.next() >> 62);
    a.scale = rng.uniform(0.9, 1.1);
    for (double& s : a.shift) s = rng.uniform(-0.1, 0.1);
    return a;
}

void augment(Mesh& m, const Augmentation& a) {
    if (a.is_identity()) return;
    const int turns = ((a.quarter_turns % 4) + 4) % 4;
    for (Vec3& p : m.positions) {
        double x = p[0], z = p[2];
        for (int i = 0; i < turns; ++i) {  // exact quarter turns, no trigonometry
            const double nx = z, nz = -x;
            x = nx, z = nz;
        }
        p = {fp::mul(x, a.scale) + a.shift[0], fp::mul(p[1], a.scale) + a.shift[1], fp::mul(z, a.scale) + a.shift[2]};
    }
}

}  // namespace pmtok
