// The cgal engine: CGAL's edge_collapse with Garland-Heckbert plane costs, the cheaper endpoint as
// placement, Bounded_normal_change_placement around it, and no stop before exhaustion, on pmtok's own
// prepared mesh. (simplify_reference.cpp is the reference's exact configuration.)
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>  // first: the policies rely on its declarations
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>

#include "progressive/collapse_record.hpp"
#include "progressive/engines.hpp"
#include "util/fp.hpp"  // refuses -ffast-math; CGAL's arithmetic relies on -ffp-contract=off (docs/format.md)

namespace SMS = CGAL::Surface_mesh_simplification;

namespace pmtok {
namespace {

using Policies = SMS::GarlandHeckbert_plane_policies<SurfaceMesh, Kernel>;

// The endpoint whose own position costs less under the merged quadric (ties: p0).
struct CheaperEndpoint {
    const Policies* policies;
    template <typename Profile>
    boost::optional<typename Profile::Point> operator()(const Profile& profile) const {
        const auto c0 = policies->get_cost()(profile, boost::optional<typename Profile::Point>(profile.p0()));
        const auto c1 = policies->get_cost()(profile, boost::optional<typename Profile::Point>(profile.p1()));
        return (*c1 < *c0) ? profile.p1() : profile.p0();
    }
};

struct NeverStop {
    template <typename Profile>
    bool operator()(const typename Profile::FT&, const Profile&, std::size_t, std::size_t) const {
        return false;
    }
};

}  // namespace

ProgressiveMesh simplify_cgal(const QuantizedMesh& mesh, SimplifyReport& report) {
    const auto start = SteadyClock::now();
    SurfaceMesh sm = build_surface_mesh(mesh);
    Policies policies(sm);
    SMS::Bounded_normal_change_placement<CheaperEndpoint> placement(CheaperEndpoint{&policies});
    return record_edge_collapse(sm, NeverStop{},
                                CGAL::parameters::get_cost(policies.get_cost()).get_placement(placement), mesh.bins,
                                start, report);
}

}  // namespace pmtok
