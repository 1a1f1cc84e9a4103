// The fast engine's mesh: a corner table, 12 bytes per corner. Corner c = 3 * face + i is the
// halfedge from corners[c].vertex to corners[next(c)].vertex; its opposite is its twin or kNone on
// the border. Border halfedges are not stored, which is what makes it several times smaller than a
// Surface_mesh; a face's three corners share a cache line or two.
#pragma once

#include "util/no_index.hpp"
#include <cstdint>
#include <vector>

#include "pmtok/types.hpp"
#include "util/huge_pages.hpp"

namespace pmtok {

struct CornerMesh {
    static constexpr uint32_t kNone = kNoIndex;

    struct Corner {
        uint32_t vertex;    // kNone once the face is removed
        uint32_t opposite;  // the twin corner, kNone on the border
        uint32_t edge;      // the undirected edge id
    };
    HugeVector<Corner> corners;
    HugeVector<uint32_t> corner_of;    // per vertex: one corner leaving it; kNone once removed
    HugeVector<uint32_t> edge_corner;  // per edge: one live corner of it
    uint32_t bins = 0;

    static uint32_t next(uint32_t c) { return c % 3 == 2 ? c - 2 : c + 1; }
    static uint32_t prev(uint32_t c) { return c % 3 == 0 ? c + 2 : c - 1; }
    size_t edges() const { return edge_corner.size(); }

    // f(c) for every corner leaving v; returns whether v is on the border. Forward steps rotate to
    // the face across the edge (prev(c)); at the border the rest of the fan lies the other way.
    template <typename F>
    bool for_each_corner(uint32_t v, F&& f) const {
        const uint32_t first = corner_of[v];
        for (uint32_t c = first;;) {
            f(c);
            c = corners[prev(c)].opposite;
            if (c == first) return false;
            if (c == kNone) break;
        }
        for (uint32_t o = corners[first].opposite; o != kNone;) {
            const uint32_t c = next(o);
            f(c);
            o = corners[c].opposite;
        }
        return true;
    }

    // f(neighbour, edge id) for every edge at v (a border vertex has one more edge than faces: the
    // one after the fan's last face); returns whether v is on the border.
    template <typename F>
    bool for_each_edge(uint32_t v, F&& f) const {
        uint32_t last = kNone;
        const bool border = for_each_corner(v, [&](uint32_t c) {
            f(corners[next(c)].vertex, corners[c].edge);
            if (corners[prev(c)].opposite == kNone) last = prev(c);
        });
        if (border) f(corners[last].vertex, corners[last].edge);
        return border;
    }
};

// Builds the corner table of `mesh`, checking every precondition of simplify() on the way. Edge ids
// are given in order of first use in face order (docs/format.md), which is also how a Surface_mesh
// numbers them when the faces are added in that order; build_surface_mesh relies on it.
// Throws pmtok::Error(invalid_argument) when the faces are not an oriented manifold.
CornerMesh build_corner_mesh(const QuantizedMesh& mesh);

// The live vertices and faces, compacted; position(v) gives vertex v's grid point.
template <typename Position>
QuantizedMesh extract_mesh(const CornerMesh& m, Position&& position) {
    QuantizedMesh out;
    out.bins = m.bins;
    HugeVector<uint32_t> id(m.corner_of.size(), CornerMesh::kNone);
    for (uint32_t v = 0; v < m.corner_of.size(); ++v) {
        if (m.corner_of[v] == CornerMesh::kNone) continue;
        id[v] = uint32_t(out.positions.size());
        out.positions.push_back(position(v));
    }
    for (size_t c = 0; c < m.corners.size(); c += 3)
        if (m.corners[c].vertex != CornerMesh::kNone)
            out.faces.push_back({id[m.corners[c].vertex], id[m.corners[c + 1].vertex], id[m.corners[c + 2].vertex]});
    return out;
}

}  // namespace pmtok
