// The fast engine's mesh: a corner table, 12 bytes per corner. Corner c = 3 * face + i is the
// halfedge from vertex[c] to vertex[next(c)]; opposite[c] is its twin or kNone on the border. Border
// halfedges are not stored, which is what makes it several times smaller than a Surface_mesh.
#pragma once

#include <cstdint>
#include <vector>

#include "pmtok/types.hpp"

namespace pmtok {

struct CornerMesh {
    static constexpr uint32_t kNone = ~uint32_t(0);

    std::vector<uint32_t> vertex;       // per corner; kNone once its face is removed
    std::vector<uint32_t> opposite;     // per corner
    std::vector<uint32_t> edge;         // per corner: the undirected edge id
    std::vector<uint32_t> corner_of;    // per vertex: one corner leaving it; kNone once removed
    std::vector<uint32_t> edge_corner;  // per edge: one live corner of it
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
            c = opposite[prev(c)];
            if (c == first) return false;
            if (c == kNone) break;
        }
        for (uint32_t o = opposite[first]; o != kNone;) {
            const uint32_t c = next(o);
            f(c);
            o = opposite[c];
        }
        return true;
    }

    // f(neighbour, edge id) for every edge at v (a border vertex has one more edge than faces);
    // returns whether v is on the border.
    template <typename F>
    bool for_each_edge(uint32_t v, F&& f) const {
        const uint32_t first = corner_of[v];
        for (uint32_t c = first;;) {
            f(vertex[next(c)], edge[c]);
            const uint32_t p = prev(c);
            c = opposite[p];
            if (c == first) return false;
            if (c == kNone) {
                f(vertex[p], edge[p]);
                break;
            }
        }
        for (uint32_t o = opposite[first]; o != kNone;) {
            const uint32_t c = next(o);
            f(vertex[next(c)], edge[c]);
            o = opposite[c];
        }
        return true;
    }
};

// Builds the corner table of `mesh`, checking every precondition of simplify() on the way (the
// same checks, in the same order and words, as build_surface_mesh). Edge ids are given in order of
// first use in face order, as build_surface_mesh gives them, so ties in the queue break the same way.
// Throws pmtok::Error(invalid_argument) when the faces are not an oriented manifold.
CornerMesh build_corner_mesh(const QuantizedMesh& mesh);

// The live vertices and faces, compacted; vertex v's position is grid[v].
QuantizedMesh extract_mesh(const CornerMesh& m, const std::vector<GridPoint>& grid);

}  // namespace pmtok
