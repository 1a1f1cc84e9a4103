#include "pmtok/prepare.hpp"
#include "util/fp.hpp"
#include "util/random.hpp"

namespace pmtok {

Augmentation random_augmentation(uint64_t seed, uint64_t key, uint32_t variant) {
    Augmentation a;
    if (variant == 0) return a;
    RandomStream rng = RandomStream::of(seed, key, variant);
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
