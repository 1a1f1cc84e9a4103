// pmtok's own collapse loop on a corner table: cheapest valid half-edge collapse first (an indexed
// heap), exact integer geometric predicates. See progressive.hpp for the contract.
#include <algorithm>

#include "progressive/engines.hpp"
#include "progressive/corner_mesh.hpp"
#include "progressive/quadric.hpp"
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
    static constexpr uint32_t kNone = CornerMesh::kNone;

    explicit FastSimplifier(const QuantizedMesh& mesh)
        : m_(build_corner_mesh(mesh)), grid_(mesh.positions), queue_(m_.edges()) {
        const size_t nv = grid_.size(), ne = m_.edges();
        quadric_.assign(nv, Quadric{});
        mark_.assign(nv, 0);
        parked_at_.assign(nv, 0);
        cost_.assign(ne, 0);
        keep_source_.assign(ne, 0);
        // Summed in the order build_surface_mesh's faces and halfedges come, so the floating-point
        // sums (and hence every tie) are the ones CGAL's policies see.
        for (uint32_t c0 = 0; c0 < m_.vertex.size(); c0 += 3) {
            const uint32_t a = m_.vertex[c0], b = m_.vertex[c0 + 1], c = m_.vertex[c0 + 2];
            const Quadric q = face_quadric(grid_[b], grid_[c], grid_[a]);
            quadric_[a] += q, quadric_[b] += q, quadric_[c] += q;
            for (uint32_t k = c0; k < c0 + 3; ++k) {
                if (m_.opposite[k] != kNone) continue;
                const uint32_t u = m_.vertex[k], v = m_.vertex[next(k)], w = m_.vertex[prev(k)];
                const Quadric bq = border_quadric(grid_[u], grid_[v], grid_[w]);
                quadric_[u] += bq, quadric_[v] += bq;
            }
        }
        for (uint32_t e = 0; e < ne; ++e) {
            evaluate(e);
            queue_.set(e, cost_[e]);
        }
    }

    ProgressiveMesh run(SimplifyReport& report) {
        std::vector<VSplit> collapses;
        // An edge refused now leaves the queue ("parked") until its neighbourhood changes.
        while (!queue_.empty()) {
            const uint32_t e = queue_.pop();
            Edge edge = orient(e);
            VSplit record;
            switch (check(edge, record)) {
                case Verdict::ok: break;
                case Verdict::topology: ++report.rejected_by_topology, park(edge); continue;
                case Verdict::geometry: ++report.rejected_by_geometry, park(edge); continue;
            }
            collapse(edge);
            collapses.push_back(record);
        }
        report.collapses = collapses.size();
        ProgressiveMesh pm;
        pm.base = extract_mesh(m_, grid_);
        std::reverse(collapses.begin(), collapses.end());  // in place: no second copy at the peak
        pm.splits = std::move(collapses);
        return pm;
    }

private:
    enum class Verdict { ok, topology, geometry };

    // A collapse of t into s: the corners of t -> s and s -> t (kNone on the border side).
    struct Edge {
        uint32_t s, t, ts, st;
    };

    static uint32_t next(uint32_t c) { return CornerMesh::next(c); }
    bool parked(uint32_t e) const { return !queue_.contains(e); }  // any live edge out of the queue
    void park(const Edge& e) { ++parked_at_[e.s], ++parked_at_[e.t]; }
    // Puts edge e (with ends a, b) back in the queue with its cost as it stands.
    void unpark(uint32_t e, uint32_t a, uint32_t b) {
        --parked_at_[a], --parked_at_[b];
        queue_.set(e, cost_[e]);
    }
    static uint32_t prev(uint32_t c) { return CornerMesh::prev(c); }

    Edge orient(uint32_t e) const {
        const uint32_t c = m_.edge_corner[e], o = m_.opposite[c];
        const uint32_t a = m_.vertex[c], b = m_.vertex[next(c)];
        return keep_source_[e] ? Edge{a, b, o, c} : Edge{b, a, c, o};
    }

    // Cost of the edge in its cheaper direction (the survivor keeps its own position).
    void evaluate(uint32_t e) {
        const uint32_t c = m_.edge_corner[e];
        const uint32_t a = m_.vertex[c], b = m_.vertex[next(c)];
        const Quadric q = quadric_[a] + quadric_[b];
        const double ca = q.evaluate(grid_[a]), cb = q.evaluate(grid_[b]);
        bool keep_a = ca < cb;
        if (ca == cb) keep_a = pack(grid_[a]) < pack(grid_[b]);
        keep_source_[e] = keep_a;
        cost_[e] = keep_a ? ca : cb;
    }

    Verdict check(const Edge& e, VSplit& record) {
        const uint32_t s = e.s, t = e.t;
        record.s = grid_[s], record.t = grid_[t];
        record.has_l = e.ts != kNone;
        record.has_r = e.st != kNone;
        if (record.has_l) record.l = grid_[m_.vertex[prev(e.ts)]];
        if (record.has_r) record.r = grid_[m_.vertex[prev(e.st)]];

        // Link condition: s and t share exactly the apexes of the faces on the edge.
        ++epoch_;
        size_t s_degree = 0, t_degree = 0, common = 0;
        const bool s_border = m_.for_each_edge(s, [&](uint32_t x, uint32_t) {
            mark_[x] = epoch_;
            ++s_degree;
        });
        const bool t_border = m_.for_each_edge(t, [&](uint32_t x, uint32_t) {
            common += x != s && mark_[x] == epoch_;
            ++t_degree;
        });
        if (common != size_t(record.has_l) + size_t(record.has_r)) return Verdict::topology;
        if (record.has_l && record.has_r) {
            if (s_border && t_border) return Verdict::topology;                 // would pinch the surface
            if (s_degree == 3 && t_degree == 3 && !s_border && !t_border) return Verdict::topology;  // tetrahedron
        } else {
            // A lone triangle (all three edges on the border) is as coarse as an open part gets.
            const uint32_t inner = record.has_l ? e.ts : e.st;
            if (m_.opposite[next(inner)] == kNone && m_.opposite[prev(inner)] == kNone) return Verdict::topology;
        }

        // Geometry: the faces that move from t to s keep a positive-area normal on the same side.
        const GridPoint& ps = grid_[s];
        const GridPoint& pt = grid_[t];
        bool flips = false;
        m_.for_each_corner(t, [&](uint32_t c) {
            const uint32_t y = m_.vertex[next(c)], x = m_.vertex[prev(c)];  // face (x, t, y)
            if (flips || x == s || y == s) return;
            const I3 xy = isub(grid_[y], grid_[x]);
            const I3 before = icross(isub(pt, grid_[x]), xy);
            const I3 after = icross(isub(ps, grid_[x]), xy);
            flips = idot(before, after) <= 0;
        });
        return flips ? Verdict::geometry : Verdict::ok;
    }

    // Removes the face of corner c, one of whose edges is the collapsing one, in the direction the
    // face runs it (x -> y, apex z). As CGAL's collapse_edge does, the edge z-x goes and y-z stays;
    // the faces beyond them become twins across it. Returns a live corner leaving s.
    uint32_t remove_face(uint32_t c) {
        const uint32_t gone = prev(c), kept = next(c);
        const uint32_t o_gone = m_.opposite[gone], o_kept = m_.opposite[kept];
        const uint32_t kept_edge = m_.edge[kept], gone_edge = m_.edge[gone];
        if (parked(gone_edge)) --parked_at_[m_.vertex[gone]], --parked_at_[m_.vertex[c]];
        queue_.remove(gone_edge);
        if (o_gone != kNone) m_.opposite[o_gone] = o_kept, m_.edge[o_gone] = kept_edge;
        if (o_kept != kNone) m_.opposite[o_kept] = o_gone;
        m_.edge_corner[kept_edge] = o_gone != kNone ? o_gone : o_kept;
        // The apex z keeps a corner; of x and y (s and t, renamed to s) so does s.
        const uint32_t apex = m_.vertex[gone];
        m_.corner_of[apex] = o_kept != kNone ? o_kept : next(o_gone);
        const uint32_t leaving_s = o_gone != kNone ? o_gone : next(o_kept);
        m_.vertex[c] = m_.vertex[gone] = m_.vertex[kept] = kNone;
        return leaving_s;
    }

    void collapse(const Edge& e) {
        const uint32_t s = e.s, t = e.t;
        m_.for_each_corner(t, [&](uint32_t c) { m_.vertex[c] = s; });
        parked_at_[s] += parked_at_[t];  // t's edges are s's now
        // Face t -> s -> l keeps s-l; face s -> t -> r keeps t-r (which becomes s-r) — see remove_face.
        uint32_t leaving_s = kNone;
        if (e.ts != kNone) leaving_s = remove_face(e.ts);
        if (e.st != kNone) leaving_s = remove_face(e.st);
        m_.corner_of[s] = leaving_s;
        m_.corner_of[t] = kNone;
        quadric_[s] = quadric_[s] + quadric_[t];

        m_.for_each_edge(s, [&](uint32_t x, uint32_t a) {
            evaluate(a);
            if (parked(a)) --parked_at_[s], --parked_at_[x];
            queue_.set(a, cost_[a]);
        });
        // Edges refused before may have become valid now that the neighbourhood changed: those at
        // s's neighbours go back in the queue. The counts spare walking the 2-ring when there are none.
        m_.for_each_edge(s, [&](uint32_t x, uint32_t) {
            if (parked_at_[x] == 0) return;
            m_.for_each_edge(x, [&](uint32_t y, uint32_t b) {
                if (parked(b)) unpark(b, x, y);
            });
        });
    }

    CornerMesh m_;
    std::vector<GridPoint> grid_;
    std::vector<Quadric> quadric_;
    std::vector<uint32_t> mark_;
    uint32_t epoch_ = 0;
    std::vector<uint32_t> parked_at_;  // per vertex: how many of its edges are parked
    std::vector<double> cost_;
    std::vector<uint8_t> keep_source_;
    IndexedHeap queue_;
};

}  // namespace

ProgressiveMesh simplify_fast(const QuantizedMesh& mesh, SimplifyReport& report) {
    return FastSimplifier(mesh).run(report);
}

}  // namespace pmtok
