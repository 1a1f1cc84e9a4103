// What the CGAL-based engines share: running CGAL's edge_collapse with each collapse recorded as a
// split, and turning the collapsed Surface_mesh and the records into a progressive mesh.
#pragma once

#include <CGAL/Surface_mesh_simplification/Edge_collapse_visitor_base.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <algorithm>
#include <vector>

#include "pmtok/progressive.hpp"
#include "progressive/surface_mesh.hpp"
#include "util/stopwatch.hpp"

namespace pmtok {

inline GridPoint to_grid(const Kernel::Point_3& p) { return {uint16_t(p.x()), uint16_t(p.y()), uint16_t(p.z())}; }

// edge_collapse copies its visitor, so the records live behind a pointer. The placement is always
// one of the endpoints (both engines place there), which becomes s.
struct CollapseRecorder : CGAL::Surface_mesh_simplification::Edge_collapse_visitor_base<SurfaceMesh> {
    std::vector<VSplit>* collapses = nullptr;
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

// M0 is what is left of `sm`; the splits are the collapses in reverse order.
inline ProgressiveMesh progressive_from_collapses(const SurfaceMesh& sm, std::vector<VSplit>&& collapses,
                                                  uint32_t bins) {
    std::vector<GridPoint> grid(sm.num_vertices() + sm.number_of_removed_vertices());
    for (VertexIndex v : sm.vertices()) grid[v.idx()] = to_grid(sm.point(v));
    ProgressiveMesh pm;
    pm.base = extract_mesh(sm, grid, bins);
    std::reverse(collapses.begin(), collapses.end());  // in place: no second copy at the peak
    pm.splits = std::move(collapses);
    return pm;
}

// edge_collapse on `sm` with `params` and a recorder added; the report's setup time runs from `start`.
template <typename Stop, typename Params>
ProgressiveMesh record_edge_collapse(SurfaceMesh& sm, const Stop& stop, const Params& params, uint32_t bins,
                                     SteadyClock::time_point start, SimplifyReport& report) {
    std::vector<VSplit> collapses;
    CollapseRecorder recorder;
    recorder.collapses = &collapses;
    report.setup_seconds = seconds_since(start);
    const auto collapse_start = SteadyClock::now();
    CGAL::Surface_mesh_simplification::edge_collapse(sm, stop, params.visitor(recorder));
    report.collapse_seconds = seconds_since(collapse_start);
    report.collapses = collapses.size();
    return progressive_from_collapses(sm, std::move(collapses), bins);
}

}  // namespace pmtok
