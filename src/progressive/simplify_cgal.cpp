// The reference configuration: CGAL's edge_collapse with Garland-Heckbert plane costs, the cheaper
// endpoint as placement, Bounded_normal_change_placement around it, and no stop before exhaustion.
#include <CGAL/Surface_mesh_simplification/Edge_collapse_visitor_base.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>

#include <algorithm>

#include "progressive/engines.hpp"
#include "progressive/surface_mesh.hpp"
#include "util/fp.hpp"  // refuses -ffast-math; CGAL's arithmetic relies on -ffp-contract=off (docs/format.md)
#include "util/stopwatch.hpp"

namespace SMS = CGAL::Surface_mesh_simplification;

namespace pmtok {
namespace {

using Policies = SMS::GarlandHeckbert_plane_policies<SurfaceMesh, Kernel>;

GridPoint to_grid(const Kernel::Point_3& p) {
    return {uint16_t(p.x()), uint16_t(p.y()), uint16_t(p.z())};
}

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

// edge_collapse copies its visitor, so the records live behind a pointer.
struct Recorder : SMS::Edge_collapse_visitor_base<SurfaceMesh> {
    std::vector<VSplit>* collapses;
    template <typename Profile>
    void OnCollapsing(const Profile& profile, const boost::optional<typename Profile::Point>& placement) {
        if (!placement) return;
        const bool keep_v0 = *placement == profile.p0();
        VSplit v;
        v.s = to_grid(keep_v0 ? profile.p0() : profile.p1());
        v.t = to_grid(keep_v0 ? profile.p1() : profile.p0());
        // l sees the directed edge t -> s, r sees s -> t; vL is across v0 -> v1, vR across v1 -> v0.
        const bool left = profile.left_face_exists(), right = profile.right_face_exists();
        v.has_l = keep_v0 ? right : left;
        v.has_r = keep_v0 ? left : right;
        const auto& vpm = profile.vertex_point_map();
        if (v.has_l) v.l = to_grid(get(vpm, keep_v0 ? profile.vR() : profile.vL()));
        if (v.has_r) v.r = to_grid(get(vpm, keep_v0 ? profile.vL() : profile.vR()));
        collapses->push_back(v);
    }
};

}  // namespace

ProgressiveMesh simplify_cgal(const QuantizedMesh& mesh, SimplifyReport& report) {
    const auto start = SteadyClock::now();
    SurfaceMesh sm = build_surface_mesh(mesh);
    Policies policies(sm);
    SMS::Bounded_normal_change_placement<CheaperEndpoint> placement(CheaperEndpoint{&policies});
    std::vector<VSplit> collapses;
    Recorder recorder;
    recorder.collapses = &collapses;
    report.setup_seconds = seconds_since(start);
    const auto collapse_start = SteadyClock::now();
    SMS::edge_collapse(sm, NeverStop{},
                       CGAL::parameters::get_cost(policies.get_cost()).get_placement(placement).visitor(recorder));
    report.collapse_seconds = seconds_since(collapse_start);
    report.collapses = collapses.size();

    std::vector<GridPoint> grid(sm.num_vertices() + sm.number_of_removed_vertices());
    for (VertexIndex v : sm.vertices()) grid[v.idx()] = to_grid(sm.point(v));
    ProgressiveMesh pm;
    pm.base = extract_mesh(sm, grid, mesh.bins);
    std::reverse(collapses.begin(), collapses.end());  // in place: no second copy at the peak
    pm.splits = std::move(collapses);
    return pm;
}

}  // namespace pmtok
