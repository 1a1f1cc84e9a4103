// pmtok's own collapse loop: cheapest valid half-edge collapse first, lazy priority queue,
// exact integer geometric predicates. See progressive.hpp for the contract.
#include <CGAL/boost/graph/Euler_operations.h>

#include <algorithm>

#include "progressive/engines.hpp"
#include "progressive/quadric.hpp"
#include "progressive/surface_mesh.hpp"
#include "util/flat_map.hpp"
#include "util/indexed_heap.hpp"

namespace pmtok {
namespace {

using I128 = __int128;

struct I3 {
    int64_t x, y, z;
};
inline I3 isub(const GridPoint& a, const GridPoint& b) {
    return {int64_t(a[0]) - b[0], int64_t(a[1]) - b[1], int64_t(a[2]) - b[2]};
}
inline I3 icross(const I3& a, const I3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline I128 idot(const I3& a, const I3& b) { return I128(a.x) * b.x + I128(a.y) * b.y + I128(a.z) * b.z; }

class FastSimplifier {
public:
    explicit FastSimplifier(const QuantizedMesh& mesh)
        : sm_(build_surface_mesh(mesh)), grid_(mesh.positions), bins_(mesh.bins), queue_(sm_.number_of_edges()) {
        const size_t nv = sm_.number_of_vertices(), ne = sm_.number_of_edges();
        quadric_.assign(nv, Quadric{});
        mark_.assign(nv, 0);
        cost_.assign(ne, 0);
        keep_target_.assign(ne, 0);
        for (FaceIndex f : sm_.faces()) {
            const HalfedgeIndex h = sm_.halfedge(f);
            const VertexIndex a = sm_.source(h), b = sm_.target(h), c = sm_.target(sm_.next(h));
            const Quadric q = face_quadric(grid_[b], grid_[c], grid_[a]);
            quadric_[a] += q, quadric_[b] += q, quadric_[c] += q;
            for (HalfedgeIndex e : CGAL::halfedges_around_face(h, sm_)) {
                if (!sm_.is_border(sm_.opposite(e))) continue;
                const VertexIndex u = sm_.source(e), v = sm_.target(e), w = sm_.target(sm_.next(e));
                const Quadric bq = border_quadric(grid_[u], grid_[v], grid_[w]);
                quadric_[u] += bq, quadric_[v] += bq;
            }
        }
        for (EdgeIndex e : sm_.edges()) {
            evaluate(e);
            queue_.set(uint32_t(e.idx()), cost_[e]);
        }
    }

    ProgressiveMesh run(SimplifyReport& report) {
        std::vector<VSplit> collapses;
        // An edge refused now leaves the queue ("parked") until its neighbourhood changes.
        while (!queue_.empty()) {
            const EdgeIndex e(queue_.pop());
            HalfedgeIndex ts = sm_.halfedge(e);  // t -> s
            if (!keep_target_[e]) ts = sm_.opposite(ts);
            VSplit record;
            switch (check(ts, record)) {
                case Verdict::ok: break;
                case Verdict::topology: ++report.rejected_by_topology; continue;
                case Verdict::geometry: ++report.rejected_by_geometry; continue;
            }
            collapse(ts);
            collapses.push_back(record);
        }
        report.collapses = collapses.size();
        ProgressiveMesh pm;
        pm.base = extract_mesh(sm_, grid_, bins_);
        std::reverse(collapses.begin(), collapses.end());  // in place: no second copy at the peak
        pm.splits = std::move(collapses);
        return pm;
    }

private:
    enum class Verdict { ok, topology, geometry };

    // Cost of the edge in its cheaper direction (the survivor keeps its own position).
    void evaluate(EdgeIndex e) {
        const HalfedgeIndex h = sm_.halfedge(e);
        const VertexIndex a = sm_.source(h), b = sm_.target(h);
        const Quadric q = quadric_[a] + quadric_[b];
        const double ca = q.evaluate(grid_[a]), cb = q.evaluate(grid_[b]);
        bool keep_b = cb < ca;
        if (ca == cb) keep_b = pack(grid_[b]) < pack(grid_[a]);
        keep_target_[e] = keep_b;
        cost_[e] = keep_b ? cb : ca;
    }

    Verdict check(HalfedgeIndex ts, VSplit& record) {
        const HalfedgeIndex st = sm_.opposite(ts);
        const VertexIndex t = sm_.source(ts), s = sm_.target(ts);
        record.s = grid_[s], record.t = grid_[t];
        record.has_l = !sm_.is_border(ts);
        record.has_r = !sm_.is_border(st);
        if (record.has_l) record.l = grid_[sm_.target(sm_.next(ts))];
        if (record.has_r) record.r = grid_[sm_.target(sm_.next(st))];

        // Link condition: s and t share exactly the apexes of the faces on the edge.
        ++epoch_;
        bool s_border = false, t_border = false;
        size_t s_degree = 0, t_degree = 0;
        for (HalfedgeIndex h : CGAL::halfedges_around_target(s, sm_)) {
            mark_[sm_.source(h)] = epoch_;
            s_border |= sm_.is_border(h) || sm_.is_border(sm_.opposite(h));
            ++s_degree;
        }
        size_t common = 0;
        for (HalfedgeIndex h : CGAL::halfedges_around_target(t, sm_)) {
            const VertexIndex x = sm_.source(h);
            if (x != s && mark_[x] == epoch_) ++common;
            t_border |= sm_.is_border(h) || sm_.is_border(sm_.opposite(h));
            ++t_degree;
        }
        if (common != size_t(record.has_l) + size_t(record.has_r)) return Verdict::topology;
        if (record.has_l && record.has_r) {
            if (s_border && t_border) return Verdict::topology;                 // would pinch the surface
            if (s_degree == 3 && t_degree == 3 && !s_border && !t_border) return Verdict::topology;  // tetrahedron
        } else {
            // A lone triangle (all three edges on the border) is as coarse as an open part gets.
            const HalfedgeIndex inner = record.has_l ? ts : st;
            if (sm_.is_border(sm_.opposite(sm_.next(inner))) && sm_.is_border(sm_.opposite(sm_.prev(inner))))
                return Verdict::topology;
        }

        // Geometry: the faces that move from t to s keep a positive-area normal on the same side.
        const GridPoint& ps = grid_[s];
        const GridPoint& pt = grid_[t];
        for (HalfedgeIndex h : CGAL::halfedges_around_target(t, sm_)) {
            if (sm_.is_border(h)) continue;
            const VertexIndex x = sm_.source(h), y = sm_.target(sm_.next(h));  // face (x, t, y)
            if (x == s || y == s) continue;
            const I3 xy = isub(grid_[y], grid_[x]);
            const I3 before = icross(isub(pt, grid_[x]), xy);
            const I3 after = icross(isub(ps, grid_[x]), xy);
            if (idot(before, after) <= 0) return Verdict::geometry;
        }
        return Verdict::ok;
    }

    void collapse(HalfedgeIndex ts) {
        const VertexIndex t = sm_.source(ts), s = sm_.target(ts);
        const EdgeIndex e = sm_.edge(ts);
        // The collapse removes, per face on the edge, one of its two other edges (which one is CGAL's
        // choice): note them all and drop from the queue those that are gone afterwards.
        const HalfedgeIndex st = sm_.opposite(ts);
        const EdgeIndex around[4] = {sm_.edge(sm_.prev(ts)), sm_.edge(sm_.next(ts)), sm_.edge(sm_.prev(st)),
                                     sm_.edge(sm_.next(st))};
        const Quadric merged = quadric_[s] + quadric_[t];
        const GridPoint keep = grid_[s];
        const Kernel::Point_3 point = sm_.point(s);
        // CGAL keeps the target of the edge's first halfedge; give that vertex s's data.
        const VertexIndex v = CGAL::Euler::collapse_edge(e, sm_);
        for (EdgeIndex a : around)
            if (sm_.is_removed(a)) queue_.remove(uint32_t(a.idx()));
        grid_[v] = keep;
        sm_.point(v) = point;
        quadric_[v] = merged;

        for (HalfedgeIndex h : CGAL::halfedges_around_target(v, sm_)) {
            const EdgeIndex a = sm_.edge(h);
            evaluate(a);
            queue_.set(uint32_t(a.idx()), cost_[a]);
        }
        // Edges refused before may have become valid now that the neighbourhood changed.
        for (HalfedgeIndex h : CGAL::halfedges_around_target(v, sm_)) {
            for (HalfedgeIndex g : CGAL::halfedges_around_target(sm_.source(h), sm_)) {
                const uint32_t b = uint32_t(sm_.edge(g).idx());
                if (!queue_.contains(b)) queue_.set(b, cost_[b]);
            }
        }
    }

    SurfaceMesh sm_;
    std::vector<GridPoint> grid_;
    uint32_t bins_;
    std::vector<Quadric> quadric_;
    std::vector<uint32_t> mark_;
    uint32_t epoch_ = 0;
    std::vector<double> cost_;
    std::vector<uint8_t> keep_target_;
    IndexedHeap queue_;
};

}  // namespace

ProgressiveMesh simplify_fast(const QuantizedMesh& mesh, SimplifyReport& report) {
    return FastSimplifier(mesh).run(report);
}

}  // namespace pmtok
