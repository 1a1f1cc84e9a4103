// The peers pmtok's encoder is compared with, each on the same quantized mesh (grid coordinates as
// the points, so every tool sees exactly pmtok's input). Construction builds the peer's own mesh
// structure once (benchmarked on its own); reset() makes a fresh working copy outside the timed
// region; run() simplifies that copy to exhaustion.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "pmtok/types.hpp"

namespace bench {

// A peer's simplification to exhaustion on that library's own mesh structure, built once from the
// prepared mesh. reset() makes a fresh working copy (untimed), run() simplifies it.
template <typename Library>
class PeerCollapse {
public:
    explicit PeerCollapse(const pmtok::QuantizedMesh& mesh);
    ~PeerCollapse();
    PeerCollapse(PeerCollapse&&) noexcept;
    void reset();
    size_t run();          // collapses performed
    size_t faces() const;  // live faces of the working copy

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// CGAL::Surface_mesh_simplification::edge_collapse on Surface_mesh<Simple_cartesian<double>::Point_3>:
// GarlandHeckbert_plane_policies cost, placement = the endpoint (p0 or p1) of lower GH cost under the
// merged quadric (ties: p0), a stop predicate that never stops, default visitor (no recording), no
// Bounded_normal_change filter.
struct CgalLibrary;
using CgalEdgeCollapse = PeerCollapse<CgalLibrary>;

// OpenMesh Decimater::DecimaterT with ModQuadricT (no error bound: unset_max_err) and
// ModNormalFlippingT (default 90 degrees), decimate_to(0), on a TriMesh with double points.
struct OpenMeshLibrary;
using OpenMeshDecimater = PeerCollapse<OpenMeshLibrary>;

// meshopt_simplify (meshoptimizer 0.18) with target_index_count 0 and target_error FLT_MAX, options 0
// (no meshopt_SimplifyLockBorder: border vertices may then slide along the border, as pmtok's
// collapses may). The input buffers are built at construction; run() never changes them.
class MeshoptSimplify {
public:
    explicit MeshoptSimplify(const pmtok::QuantizedMesh& mesh);
    size_t run();  // faces of the result

private:
    std::vector<float> positions_;
    std::vector<unsigned int> indices_, destination_;
};

}  // namespace bench
