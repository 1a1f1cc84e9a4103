// The reference engine: the configuration of the authors' tokenizer (zx1239856/VertexRegen), so that
// its sequences are theirs byte for byte (docs/format.md §3.1). What differs from the cgal engine:
// - the Surface_mesh is built by CGAL's polygon_soup_to_polygon_mesh, from the vertex and face order
//   that Preparation::reference leaves, which fixes CGAL's edge numbering and so the ties of its queue;
// - the placement picks an endpoint by the quadric along the edge when that vanishes (see
//   EndpointQuadrics::construct_optimal_point);
// - an edge-constraint map that constrains nothing is passed: it makes CGAL collapse through the
//   constrained variant of Euler::collapse_edge, which may keep other edges than the plain one;
// - the stop predicate ends at a single triangle.
// The last two change no dev-corpus sequence (docs/format.md §3.1) but are the reference's.
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>  // first: the policies rely on its declarations
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>

#include <array>

#include "pmtok/error.hpp"
#include "progressive/collapse_record.hpp"
#include "progressive/engines.hpp"
#include "util/fp.hpp"  // refuses -ffast-math; CGAL's arithmetic relies on -ffp-contract=off (docs/format.md)

namespace SMS = CGAL::Surface_mesh_simplification;

namespace pmtok {
namespace {

using PlaneQuadrics = SMS::internal::Plane_quadric_calculator<SurfaceMesh, Kernel>;
using Matrices = SMS::internal::GarlandHeckbert_matrix_types<Kernel>;

// Plane quadrics whose "optimal point" is always an endpoint. With d = p1 - p0 the cost along the
// edge is a t^2 + b t + c; when a is exactly 0 the cost is linear in t and its sign of b decides,
// otherwise the endpoint of lower cost (ties: p0). The products are CGAL's own expressions, so each
// comparison sees the same doubles as the reference's.
struct EndpointQuadrics : PlaneQuadrics {
    Matrices::Col_4 construct_optimal_point(const Matrices::Mat_4& q, const Matrices::Col_4& p0,
                                            const Matrices::Col_4& p1) const {
        const Matrices::Col_4 d = p1 - p0;
        const double a = (d.transpose() * q * d)(0, 0);
        const double b = 2 * (p0.transpose() * q * d)(0, 0);
        if (a == 0) return b < 0 ? p1 : p0;
        const double cost0 = (p0.transpose() * q * p0)(0, 0);
        const double cost1 = (p1.transpose() * q * p1)(0, 0);
        return cost0 > cost1 ? p1 : p0;
    }
};

struct EndpointPolicies : SMS::internal::GarlandHeckbert_cost_and_placement<EndpointQuadrics, SurfaceMesh, Kernel> {
    using Base = SMS::internal::GarlandHeckbert_cost_and_placement<EndpointQuadrics, SurfaceMesh, Kernel>;
    explicit EndpointPolicies(SurfaceMesh& sm) : Base(sm, EndpointQuadrics(), 100) {}
    using Base::operator();
};

// Ends at a single triangle (the reference's targets: 1 face and 3 vertices).
struct StopAtTriangle {
    template <typename Profile>
    bool operator()(const typename Profile::FT&, const Profile& profile, std::size_t, std::size_t) const {
        const SurfaceMesh& sm = profile.surface_mesh();
        return sm.number_of_faces() <= 1 && sm.number_of_vertices() <= 3;
    }
};

// Constrains no edge; see the file comment for why it is passed at all.
struct NoConstrainedEdge {
    using category = boost::readable_property_map_tag;
    using value_type = bool;
    using reference = bool;
    using key_type = EdgeIndex;
    friend bool get(const NoConstrainedEdge&, EdgeIndex) { return false; }
};

SurfaceMesh build_from_soup(const QuantizedMesh& mesh) {
    std::vector<Kernel::Point_3> points;
    points.reserve(mesh.positions.size());
    for (const GridPoint& p : mesh.positions) points.emplace_back(p[0], p[1], p[2]);
    std::vector<std::array<size_t, 3>> polygons(mesh.faces.size());
    for (size_t f = 0; f < mesh.faces.size(); ++f)
        for (int k = 0; k < 3; ++k) polygons[f][k] = mesh.faces[f][k];
    SurfaceMesh sm;
    if (!CGAL::Polygon_mesh_processing::is_polygon_soup_a_polygon_mesh(polygons))
        throw Error(ErrorKind::invalid_argument, "the faces are not an oriented manifold");
    CGAL::Polygon_mesh_processing::polygon_soup_to_polygon_mesh(points, polygons, sm);
    if (!sm.is_valid(false)) throw Error(ErrorKind::invalid_argument, "the faces are not an oriented manifold");
    return sm;
}

}  // namespace

ProgressiveMesh simplify_reference(const QuantizedMesh& mesh, SimplifyReport& report) {
    const auto start = SteadyClock::now();
    SurfaceMesh sm = build_from_soup(mesh);
    EndpointPolicies policies(sm);
    SMS::Bounded_normal_change_placement<EndpointPolicies> placement(policies);
    return record_edge_collapse(
        sm, StopAtTriangle{},
        CGAL::parameters::edge_is_constrained_map(NoConstrainedEdge{}).get_cost(policies).get_placement(placement),
        mesh.bins, start, report);
}

}  // namespace pmtok
