// Invariants the tests assert on meshes at every level of detail.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "pmtok/prepare.hpp"
#include "pmtok/progressive.hpp"

namespace pmtok::checks {

struct ComponentTopology {
    long euler;
    size_t boundary_loops;
    bool operator<(const ComponentTopology& o) const {
        return euler != o.euler ? euler < o.euler : boundary_loops < o.boundary_loops;
    }
    bool operator==(const ComponentTopology& o) const { return euler == o.euler && boundary_loops == o.boundary_loops; }
};

struct Component {
    long euler;
    size_t boundary_loops;
    size_t faces;
};

// Each connected component's Euler characteristic, boundary loops and face count.
inline std::vector<Component> components(const QuantizedMesh& m) {
    std::vector<uint32_t> parent(m.positions.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto root = [&](uint32_t v) {
        while (parent[v] != v) v = parent[v] = parent[parent[v]];
        return v;
    };
    for (const Triangle& f : m.faces) {
        parent[root(f[1])] = root(f[0]);
        parent[root(f[2])] = root(f[0]);
    }
    std::vector<QuantizedMesh> parts;
    std::vector<int> part_of(m.positions.size(), -1);
    for (const Triangle& f : m.faces) {
        const uint32_t r = root(f[0]);
        if (part_of[r] < 0) {
            part_of[r] = int(parts.size());
            parts.push_back(QuantizedMesh{m.bins, m.positions, {}});
        }
        parts[part_of[r]].faces.push_back(f);
    }
    std::vector<Component> out;
    for (const QuantizedMesh& part : parts) {
        const Prepared p = clean(part);
        EXPECT_TRUE(p.accepted()) << p.detail;
        out.push_back({p.report.euler_characteristic, p.report.boundary_loops, part.faces.size()});
    }
    return out;
}

// (Euler characteristic, boundary loops) of each connected component, sorted.
inline std::vector<ComponentTopology> component_topology(const QuantizedMesh& m) {
    std::vector<ComponentTopology> out;
    for (const Component& c : components(m)) out.push_back({c.euler, c.boundary_loops});
    std::sort(out.begin(), out.end());
    return out;
}

inline bool has_zero_area_face(const QuantizedMesh& m) {
    for (const Triangle& f : m.faces) {
        const GridPoint &a = m.positions[f[0]], &b = m.positions[f[1]], &c = m.positions[f[2]];
        const int64_t u[3] = {int64_t(b[0]) - a[0], int64_t(b[1]) - a[1], int64_t(b[2]) - a[2]};
        const int64_t v[3] = {int64_t(c[0]) - a[0], int64_t(c[1]) - a[1], int64_t(c[2]) - a[2]};
        if (u[1] * v[2] - u[2] * v[1] == 0 && u[2] * v[0] - u[0] * v[2] == 0 && u[0] * v[1] - u[1] * v[0] == 0)
            return true;
    }
    return false;
}

}  // namespace pmtok::checks
