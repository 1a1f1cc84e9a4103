// Edge adjacency and manifold checks on an indexed triangle list. Half-edge h = 3 * face + corner
// runs from faces[f][corner] to faces[f][(corner + 1) % 3].
#pragma once

#include "util/no_index.hpp"
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pmtok/prepare.hpp"

namespace pmtok::topology {

constexpr uint32_t kNone = kNoIndex;

struct Adjacency {
    std::vector<uint32_t> opposite;  // per half-edge: the other half-edge on its edge, or kNone
    size_t edges = 0;
    size_t boundary_edges = 0;
};

// Pairs half-edges by undirected edge. Fails with non_manifold_edge when an edge has > 2 faces.
// `positions` (optional) only serves the detail message.
Rejection build_adjacency(const std::vector<Triangle>& faces, Adjacency& adj, const std::vector<GridPoint>* positions,
                          std::string* detail);

// Every vertex's faces must form one fan. Needs build_adjacency's result; orientation may be mixed.
Rejection check_vertex_fans(const std::vector<Triangle>& faces, size_t vertex_count, const Adjacency& adj,
                            const std::vector<GridPoint>* positions, std::string* detail);

// Orients each edge-connected component consistently, keeping the orientation most of its faces
// already have (ties keep the orientation of its lowest-numbered face). Reverses faces in place
// (a, b, c) -> (a, c, b) and updates adj. Fails with non_orientable, leaving faces unchanged.
Rejection orient(std::vector<Triangle>& faces, Adjacency& adj, size_t* flipped, size_t* components,
                 const std::vector<GridPoint>* positions, std::string* detail);

// True when every interior edge is traversed in opposite directions by its two faces.
bool is_consistently_oriented(const std::vector<Triangle>& faces, const Adjacency& adj);

// Number of boundary cycles. Needs a manifold, consistently oriented mesh.
size_t count_boundary_loops(const std::vector<Triangle>& faces, const Adjacency& adj);

// Removes faces until the rest is an orientable manifold: on an edge with more than two faces keep
// the first face and the first one traversing it the other way (else the second); at a vertex with
// several fans keep the largest (ties: the one with the lowest face); drop faces whose orientation
// conflicts with their already-oriented neighbours. Repeats until stable. Returns faces removed.
size_t repair(std::vector<Triangle>& faces, size_t vertex_count);

// Cutting (PrepareOptions::RepairMethod::cut). `source[h]` identifies the input vertex behind corner h
// (3 * face + corner): equal sources mean the faces were joined there before quantization. Glues the
// faces of every edge in pairs (an edge with more faces becomes several sheets), cuts the glues that
// make a component non-orientable, then gives every fan of a vertex beyond its largest a new vertex
// (ids from vertex_count on, in order of first use). Faces are rewritten in place; nothing is removed.
struct CutResult {
    std::vector<uint32_t> copy_of;  // per new vertex: the vertex it copies
    size_t edges_cut = 0;           // sheets split off non-manifold edges + glues cut for orientation
};
CutResult cut(std::vector<Triangle>& faces, size_t vertex_count, const std::vector<uint32_t>& source,
              const std::vector<GridPoint>& positions);

// Moves every used copy (the last copy_of.size() positions, each still at its original's position)
// to a free cell at Chebyshev distance 1..max_distance: first every copy, in order, at distance 1,
// then those left at distance 2, and so on; within a ring, the
// cell whose direction is closest to that of the copy's own faces minus that of the other faces at
// its position (ties: the cell that leaves the copy's face planes least, the nearer, the smaller
// offset). A cell qualifies when it is on the grid, unused, and every face of the moving vertex keeps
// a normal with positive dot product with its normal before any move (exact integers; a face flat
// before is unconstrained). A copy that finds no cell at a distance stays if its original (not
// moved yet) finds one there by the same rule, before either tries farther; when neither can, the
// copy is listed in `stuck`.
struct NudgeResult {
    bool ok = false;              // nothing stuck
    size_t moved = 0, far = 0;    // vertices moved; of them, farther than one cell
    size_t max_displacement = 0;  // Chebyshev, in cells
    std::vector<uint32_t> stuck;  // copies that could not be separated
    std::string detail;
};
NudgeResult nudge(std::vector<GridPoint>& positions, const std::vector<Triangle>& faces,
                  const std::vector<uint32_t>& copy_of, uint32_t bins, int max_distance);
// The offsets at Chebyshev distance exactly d, in lexicographic order.
std::vector<std::array<int, 3>> nudge_offsets(int d);

std::string describe(const GridPoint& p);

}  // namespace pmtok::topology
