// Progressive meshes: a base mesh M0 plus the vertex splits that undo a chain of half-edge
// collapses, so replaying the first k splits gives the mesh at level k and replaying all of them
// gives the input exactly. The split convention is specified in docs/format.md.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "pmtok/types.hpp"

namespace pmtok {

// One vertex split (s, l, r, t), by positions. Applied to M_k it creates vertex t and the faces
// (t, s, l) and (s, t, r); a missing side (has_l / has_r false, "nil") has no face. Never both nil.
struct VSplit {
    GridPoint s{}, l{}, r{}, t{};
    bool has_l = true, has_r = true;
    bool is_boundary() const { return !has_l || !has_r; }
    size_t faces_added() const { return size_t(has_l) + size_t(has_r); }
    bool operator==(const VSplit& o) const {
        return s == o.s && t == o.t && has_l == o.has_l && has_r == o.has_r && (!has_l || l == o.l) &&
               (!has_r || r == o.r);
    }
};

struct ProgressiveMesh {
    QuantizedMesh base;          // M0
    std::vector<VSplit> splits;  // splits[0] refines M0 into M1 (it undoes the last collapse)
};

enum class Engine {
    fast,  // pmtok's own collapse loop (default)
    cgal,  // CGAL's Surface_mesh_simplification::edge_collapse with pmtok's preparation
    // The reference tokenizer's exact configuration, preparation included: its sequences equal the
    // authors' (zx1239856/VertexRegen) byte for byte (docs/format.md §3.1).
    reference,
};
const char* to_string(Engine engine);
// "fast", "cgal" or "reference"; throws pmtok::Error(invalid_argument) otherwise.
Engine engine_from_string(const std::string& name);

// What simplification saw, for reports.
struct SimplifyReport {
    size_t collapses = 0;
    size_t rejected_by_topology = 0;  // candidate collapses refused by the link condition / size limits
    size_t rejected_by_geometry = 0;  // refused because a face would flip or lose all area
    // Where the time went (wall clock), to show which phase grows with the mesh. setup: building the
    // engine's mesh, the quadrics and the queue (fast engine), or the Surface_mesh and the policies
    // (cgal engine, whose own initial pricing happens inside edge_collapse and counts as collapse).
    // collapse: the collapse loop. The rest of simplify() extracts M0.
    double setup_seconds = 0;
    double collapse_seconds = 0;
};

// Collapses `mesh` to the coarsest mesh reachable by valid half-edge collapses, recording one split
// per collapse. Precondition: `mesh` is an oriented 2-manifold with unique positions and no unused
// vertices (what prepare() accepts); otherwise pmtok::Error(invalid_argument) is thrown.
ProgressiveMesh simplify(const QuantizedMesh& mesh, Engine engine = Engine::fast, SimplifyReport* report = nullptr);

// Why a split cannot be applied to the current mesh.
enum class SplitError {
    none,
    s_not_vertex,    // no vertex at s
    l_not_neighbor,  // l is not a neighbour of s
    r_not_neighbor,  // r is not a neighbour of s
    l_equals_r,
    both_nil,
    nil_at_interior,  // l or r is nil but s is not a boundary vertex
    t_occupied,       // a vertex already sits at t
};
const char* to_string(SplitError error);

// Replays a progressive mesh level by level. Level k is M0 refined by splits[0..k). Each step costs
// time proportional to the degree of the split vertex, not to the mesh size.
class LodCursor {
public:
    // Starts at level 0. Throws pmtok::Error(invalid_argument) when the base is not a valid oriented
    // manifold with unique positions.
    explicit LodCursor(ProgressiveMesh mesh);
    ~LodCursor();
    LodCursor(LodCursor&&) noexcept;
    LodCursor& operator=(LodCursor&&) noexcept;

    size_t level() const;
    size_t levels() const;  // number of splits: the finest level
    // Applies the next split; false at the finest level. Throws pmtok::Error(invalid_sequence) when
    // the split is invalid for the current mesh (the mesh is then unchanged).
    bool refine();
    bool coarsen();  // undoes the last split; false at level 0
    void seek(
        size_t level);  // clamps to levels(); throws like refine() (the mesh is then at the level before the bad split)

    // The current mesh. Vertices are numbered M0's first, then t of each split in order; faces are
    // oriented. Valid until the next step.
    const std::vector<GridPoint>& positions() const;
    const std::vector<Triangle>& faces() const;
    QuantizedMesh mesh() const;
    const ProgressiveMesh& progressive() const;

    // What the split of the current level did: its s and t (vertex numbers) and the corners
    // (3 * face + i) of older faces it moved from s to t, in no order; undoing it moves them back.
    // With the faces it appended, a viewer can step between levels without the split rule.
    // Throws pmtok::Error(invalid_argument) at level 0.
    struct Step {
        uint32_t s = 0, t = 0;
        std::vector<uint32_t> moved_corners;
    };
    Step last_step() const;

private:
    struct State;
    std::unique_ptr<State> state_;
};

// The mesh at `level` (default: the finest). Throws like LodCursor's constructor (invalid_argument,
// bad base) and refine() (invalid_sequence, bad split).
QuantizedMesh reconstruct(const ProgressiveMesh& mesh, size_t level = size_t(-1));

// ---- moving the positions of a progressive mesh ---------------------------------------------------
// Augmentation without simplifying again: the same splits, in the same order, over moved positions.
// A grid position q becomes, per axis, after the quarter turns about y ((x, z) -> (z, -x), exact):
//   q' = floor((q + 0.5 - bins / 2) * scale + bins / 2 + shift)
// i.e. the cell centre is scaled about the grid's centre and shifted (in cells), then quantized again.
struct GridTransform {
    int quarter_turns = 0;  // 0..3
    Vec3 scale{1, 1, 1};    // per axis
    Vec3 shift{0, 0, 0};    // in cells
    bool is_identity() const { return quarter_turns % 4 == 0 && scale == Vec3{1, 1, 1} && shift == Vec3{0, 0, 0}; }
};

// `pm` with every position moved by `t`. The connectivity of every level is unchanged, so the result
// replays to valid meshes exactly as `pm` does; serialize() puts its M0 in canonical order again.
// Throws pmtok::Error(invalid_argument) when a position would leave the grid or two positions would
// fall into one cell (the sequence would not decode); the message names them.
ProgressiveMesh transform_positions(const ProgressiveMesh& pm, const GridTransform& t);

// Transform number `variant` of the mesh identified by `key` (variant 0: the identity): a random
// quarter turn, a per-axis scale drawn from [1, max_scale] and reduced where the mesh would not fit
// the grid, and a shift drawn so that the mesh stays inside it. Scales of at least 1 keep distinct
// cells distinct, so transform_positions does not refuse these (it would still catch a merge). Like
// random_augmentation, the numbers depend on (seed, key, variant) alone. Throws Error(invalid_argument) for max_scale
// < 1.
GridTransform random_grid_transform(const ProgressiveMesh& pm, uint64_t seed, uint64_t key, uint32_t variant,
                                    double max_scale = 1.25);

// Face count of every level M0..Mn (each split adds one face per side it has), and the finest level
// with at most `max_faces` faces (M0 when even M0 has more).
std::vector<size_t> level_face_counts(const ProgressiveMesh& pm);
size_t finest_level_within(const std::vector<size_t>& level_face_counts, size_t max_faces);
// `count` levels evenly spaced from M0 to Mn for n = `splits`, as pmtok lod --levels picks them: level
// round(i·n/(count−1)) for i = 0 … count−1 (count 1: Mn alone), ascending, each once (fewer when n + 1 <
// count). Empty for count 0.
std::vector<size_t> evenly_spaced_levels(size_t splits, size_t count);

// Equality of two meshes as sets of oriented faces over positions (face order, vertex order and the
// starting corner of each face do not matter). bins must agree.
bool same_mesh(const QuantizedMesh& a, const QuantizedMesh& b);

}  // namespace pmtok
