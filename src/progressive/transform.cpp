// Moving the positions of a progressive mesh (augmentation without simplifying again).
#include <algorithm>
#include <cmath>
#include <string>

#include "pmtok/error.hpp"
#include "pmtok/progressive.hpp"
#include "util/fp.hpp"
#include "util/random.hpp"

namespace pmtok {
namespace {

std::string text(const GridPoint& p) {
    return "(" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + ", " + std::to_string(p[2]) + ")";
}

// Cell centres relative to the grid's centre are half-integers: exact in double, as is every step of
// the quarter turns. Only the scale and the shift round, once each, in a fixed order.
struct Mover {
    const GridTransform& t;
    uint32_t bins;
    int turns = ((t.quarter_turns % 4) + 4) % 4;
    double half = bins / 2.0;

    Vec3 centred(const GridPoint& q) const {
        double x = q[0] + 0.5 - half, y = q[1] + 0.5 - half, z = q[2] + 0.5 - half;
        for (int i = 0; i < turns; ++i) {
            const double nx = z, nz = -x;
            x = nx, z = nz;
        }
        return {x, y, z};
    }

    GridPoint operator()(const GridPoint& q) const {
        const Vec3 c = centred(q);
        GridPoint out;
        for (int a = 0; a < 3; ++a) {
            const double scaled = fp::mul(c[a], t.scale[a]);  // rounded before the sum (util/fp.hpp)
            const double cell = std::floor((scaled + half) + t.shift[a]);
            if (!(cell >= 0 && cell < bins))
                throw Error(ErrorKind::invalid_argument,
                            "the transform moves position " + text(q) + " off the grid of " + std::to_string(bins));
            out[a] = uint16_t(cell);
        }
        return out;
    }
};

uint64_t key(const GridPoint& p) { return (uint64_t(p[0]) << 32) | (uint64_t(p[1]) << 16) | p[2]; }

}  // namespace

ProgressiveMesh transform_positions(const ProgressiveMesh& pm, const GridTransform& t) {
    const uint32_t bins = pm.base.bins;
    ProgressiveMesh out;
    out.base.bins = bins;
    out.base.faces = pm.base.faces;
    out.splits = pm.splits;
    if (t.is_identity()) {
        out.base.positions = pm.base.positions;
        return out;
    }
    for (int a = 0; a < 3; ++a)
        if (!std::isfinite(t.scale[a]) || !(t.scale[a] > 0) || !std::isfinite(t.shift[a]))
            throw Error(ErrorKind::invalid_argument,
                        "the transform's scale must be positive and finite, and its shift finite");
    const Mover move{t, bins};
    // Every position the finest mesh has is in M0 or is some split's t, exactly once; the old and new
    // position of each are kept side by side to find a merge.
    std::vector<std::pair<uint64_t, GridPoint>> moved;
    moved.reserve(pm.base.positions.size() + pm.splits.size());
    out.base.positions.reserve(pm.base.positions.size());
    for (const GridPoint& p : pm.base.positions) {
        out.base.positions.push_back(move(p));
        moved.push_back({key(out.base.positions.back()), p});
    }
    for (VSplit& s : out.splits) {
        s.s = move(s.s);
        if (s.has_l) s.l = move(s.l);
        if (s.has_r) s.r = move(s.r);
        const GridPoint old_t = s.t;
        s.t = move(s.t);
        moved.push_back({key(s.t), old_t});
    }
    std::sort(moved.begin(), moved.end());
    for (size_t i = 1; i < moved.size(); ++i)
        if (moved[i].first == moved[i - 1].first)
            throw Error(ErrorKind::invalid_argument, "the transform moves positions " + text(moved[i - 1].second) +
                                                         " and " + text(moved[i].second) + " into one cell");
    return out;
}

GridTransform random_grid_transform(const ProgressiveMesh& pm, uint64_t seed, uint64_t key, uint32_t variant,
                                    double max_scale) {
    if (!(max_scale >= 1) || !std::isfinite(max_scale))
        throw Error(ErrorKind::invalid_argument, "max_scale must be at least 1, got " + std::to_string(max_scale));
    GridTransform t;
    if (variant == 0) return t;
    RandomStream rng = RandomStream::of(seed, key, variant);
    t.quarter_turns = int(rng.next() >> 62);
    // The bounds of the turned cell centres, relative to the grid's centre.
    const uint32_t bins = pm.base.bins;
    const Mover turn{t, bins};
    Vec3 lo{0, 0, 0}, hi{0, 0, 0};
    bool first = true;
    auto extend = [&](const GridPoint& q) {
        const Vec3 c = turn.centred(q);
        for (int a = 0; a < 3; ++a) {
            lo[a] = first ? c[a] : std::min(lo[a], c[a]);
            hi[a] = first ? c[a] : std::max(hi[a], c[a]);
        }
        first = false;
    };
    for (const GridPoint& p : pm.base.positions) extend(p);
    for (const VSplit& s : pm.splits) extend(s.t);
    const double half = bins / 2.0;
    for (int a = 0; a < 3; ++a) {
        // The centres span [lo, hi], half a cell inside the occupied cells; scaled by s they must stay
        // within (-half, half) with half a cell to spare on each side.
        const double span = hi[a] - lo[a];
        const double fits = span > 0 ? (2 * half - 1) / span : max_scale;
        const double s = std::max(1.0, std::min(rng.uniform(1, max_scale), fits));
        t.scale[a] = s;
        // floor(c * s + half + shift) must stay in [0, bins): shift in [-half - lo*s + 0.5, half - hi*s - 0.5].
        const double low = -half - fp::mul(lo[a], s) + 0.5, high = half - fp::mul(hi[a], s) - 0.5;
        t.shift[a] = high > low ? rng.uniform(low, high) : low;
    }
    return t;
}

}  // namespace pmtok
