// From a triangle soup to the input every later stage relies on: a quantized mesh with unique
// positions that is an oriented 2-manifold (boundaries and any number of components allowed).
//
//   normalize -> quantize -> clean (merge, drop degenerate/duplicate faces, drop unreferenced
//   vertices) -> validate (manifold edges and vertices; orient each component consistently)
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pmtok/types.hpp"

namespace pmtok {

constexpr uint32_t kMinBins = 2;
constexpr uint32_t kMaxBins = 65531;  // bins + 5 special tokens must fit 16-bit token ids

// Why a mesh cannot be used. `none` means accepted.
enum class Rejection {
    none,
    unreadable,           // the file could not be read (set by callers that read files)
    empty,                // no faces (before or after cleaning)
    non_finite,           // a NaN or infinite coordinate in a referenced vertex
    degenerate_bounds,    // all referenced vertices at one point
    non_manifold_edge,    // an edge shared by more than two faces
    non_manifold_vertex,  // the faces around a vertex form more than one fan (bow-tie)
    non_orientable,       // a component that cannot be oriented consistently (e.g. a Moebius strip)
};
const char* to_string(Rejection reason);

// Axis-aligned bounds of the referenced vertices.
struct Bounds {
    Vec3 min{0, 0, 0};
    Vec3 max{0, 0, 0};
};

// Centers the bounding box at the origin and scales uniformly so the largest extent spans [-1, 1]:
//   p' = (p - (min + max) / 2) * 2 / max_extent
// Precondition: finite bounds with max_extent > 0.
void normalize(Mesh& mesh, const Bounds& bounds);

// q = clamp(floor((p' + 1) / 2 * bins), 0, bins - 1), on normalized coordinates.
uint16_t quantize_coordinate(double normalized, uint32_t bins);
// The centre of grid cell q in [-1, 1]: (q + 0.5) / bins * 2 - 1.
double dequantize_coordinate(uint16_t q, uint32_t bins);
// Quantizes every position (which must already be normalized); faces are copied unchanged.
QuantizedMesh quantize(const Mesh& normalized, uint32_t bins);
// The mesh with every grid point replaced by its cell centre in [-1, 1].
Mesh dequantize(const QuantizedMesh& mesh);

// What cleaning and validation did and found.
struct CleanReport {
    size_t vertices_in = 0, faces_in = 0;
    size_t vertices_merged = 0;          // vertices that shared a quantized position with another
    size_t degenerate_faces = 0;         // faces dropped because two corners became one vertex
    size_t duplicate_faces = 0;          // faces dropped as an exact repeat (same cyclic order)
    size_t opposite_faces = 0;           // faces dropped as a reversed repeat of an earlier face
    size_t unreferenced_vertices = 0;    // vertices dropped because no face uses them
    size_t faces_flipped = 0;            // faces reversed to make orientation consistent
    size_t faces_removed_by_repair = 0;  // with PrepareOptions::repair (cut: only by its fallback)
    size_t vertices_cut = 0;             // cut repair: vertex copies made (one per extra fan or sheet)
    size_t copies_moved = 0;             // cut repair: vertices nudged to a free cell (a copy, or its original)
    size_t copies_moved_far = 0;         // of them, moved farther than one cell (Chebyshev)
    size_t max_displacement = 0;         // cut repair: the largest move, in grid cells (Chebyshev)
    size_t vertices_out = 0, faces_out = 0;
    size_t components = 0;  // edge-connected components
    size_t boundary_edges = 0;
    size_t boundary_loops = 0;
    long euler_characteristic = 0;  // V - E + F of the result
};
// Every field above, in declaration order, under its own name.
std::vector<Field> fields(const CleanReport& report);

// A similarity transform for data augmentation, applied after normalization and before
// quantization (quantization then clamps to the grid as usual): rotate about the up axis (y) by
// quarter_turns x 90 degrees, scale uniformly, then shift.
struct Augmentation {
    int quarter_turns = 0;  // 0..3; 1 maps (x, z) to (z, -x)
    double scale = 1;
    Vec3 shift{0, 0, 0};
    bool is_identity() const { return quarter_turns % 4 == 0 && scale == 1 && shift == Vec3{0, 0, 0}; }
};

// Augmentation number `variant` of the input identified by `key` (e.g. a content hash). Variant 0 is
// the identity (the original mesh); others draw quarter_turns from {0,1,2,3}, scale from
// [0.9, 1.1] and each shift from [-0.1, 0.1], from a generator seeded by (seed, key, variant) alone —
// the same numbers on every platform and whatever order inputs are processed in.
Augmentation random_augmentation(uint64_t seed, uint64_t key, uint32_t variant);
void augment(Mesh& normalized, const Augmentation& a);

// How PrepareOptions::repair makes usable a mesh that cleaning alone rejects (docs/format.md §2.1).
enum class RepairMethod {
    // Removes nothing: cuts the mesh at every non-manifold edge and vertex and along the edges that
    // make a component non-orientable, giving each cut-off fan its own copy of the vertex, then
    // nudges each copy to a free grid cell at most kMaxNudge cells away (nearest first, toward its
    // own faces, never flipping or flattening a face; if it cannot, its original moves instead).
    // The faces of a copy that neither can separate are removed and the mesh cut again (at most
    // kMaxCutAttempts times); what cutting leaves invalid is removed by the `remove` rule; if that
    // does not give a valid mesh, the `remove` method runs instead. The default.
    cut,
    // Removes faces, never duplicates a vertex: on an edge with more than two faces keep one
    // consistently oriented pair; at a bow-tie vertex keep the largest fan; drop the faces that make
    // a component non-orientable (what repair did before `cut` existed).
    remove,
};
const char* to_string(RepairMethod method);  // "cut", "remove"
// The method named by `name`; false (and `method` unchanged) for an unknown name.
bool parse_repair_method(const std::string& name, RepairMethod& method);
// The farthest a cut repair moves a copy, in grid cells (Chebyshev distance).
constexpr int kMaxNudge = 3;
// How often a cut repair drops the faces of copies that cannot move and cuts again.
constexpr int kMaxCutAttempts = 4;

// Which rules turn the soup into the clean mesh.
enum class Preparation {
    pmtok,  // normalize over the referenced vertices, then clean and validate as above
    // What the reference tokenizer does, for Engine::reference (docs/format.md §3.1): normalize over
    // every vertex, then CGAL's repair_polygon_soup and orient_polygon_soup; a soup that cannot be
    // oriented without duplicating a point is rejected. Never repairs (repair must be false).
    reference,
};

struct PrepareOptions {
    PrepareOptions(uint32_t bins_ = 128) : bins(bins_) {}  // so prepare(mesh, {256}) reads well
    uint32_t bins;
    Preparation preparation = Preparation::pmtok;
    Augmentation augmentation;  // identity by default
    // Repair meshes that cleaning alone rejects, by repair_method. A repair that removes more than
    // repair_max of the faces is not done (the mesh stays rejected). A mesh cleaning accepts is
    // never touched.
    bool repair = false;
    RepairMethod repair_method = RepairMethod::cut;
    double repair_max = 0.05;
};

struct Prepared {
    Rejection rejection = Rejection::none;
    std::string detail;  // for a rejection: what and where (e.g. which edge)
    QuantizedMesh mesh;  // valid when accepted()
    CleanReport report;
    bool accepted() const { return rejection == Rejection::none; }
};

// normalize + quantize + clean + validate. Throws pmtok::Error(invalid_argument) for bins outside
// [kMinBins, kMaxBins], a face index outside the positions, or repair with Preparation::reference;
// a mesh that is merely unusable is a rejection in the result, not an exception.
Prepared prepare(const Mesh& mesh, const PrepareOptions& options = {});

// The cleaning and validation steps alone, for a mesh already on the grid. Duplicate positions are
// merged; the result has unique positions, no unused vertices, and (when accepted) consistently
// oriented manifold faces. Uses options.repair, repair_method and repair_max only. Throws
// pmtok::Error(invalid_argument) when mesh.bins is outside [kMinBins, kMaxBins], a coordinate is
// not below mesh.bins, or a face index is outside the positions.
Prepared clean(const QuantizedMesh& mesh, const PrepareOptions& options = {});

// Checks without changing anything: unique positions, every index valid, no degenerate or repeated
// face, manifold edges and vertices, consistent orientation. Returns none or the first problem found.
// A face index outside the positions is a broken input rather than a finding: it throws
// pmtok::Error(invalid_argument).
Rejection check_oriented_manifold(const QuantizedMesh& mesh, std::string* detail = nullptr);

}  // namespace pmtok
