// pmtok's own collapse loop on a corner table: cheapest valid half-edge collapse first (an indexed
// heap), exact integer geometric predicates. See progressive.hpp for the contract.
#include <algorithm>
#include <array>

#include "progressive/engines.hpp"
#include "progressive/corner_mesh.hpp"
#include "progressive/quadric.hpp"
#include "util/flat_map.hpp"
#include "util/huge_pages.hpp"
#include "util/indexed_heap.hpp"
#include "util/stopwatch.hpp"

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

    explicit FastSimplifier(const QuantizedMesh& mesh) : m_(build_corner_mesh(mesh)), queue_(m_.edges()) {
        vertices_.resize(mesh.positions.size());
        for (size_t v = 0; v < vertices_.size(); ++v) vertices_[v].p = mesh.positions[v];
        // Summed face by face, corner by corner, as CGAL's policies sum them on a Surface_mesh built
        // in that order: the floating-point sums (and hence every tie) are the same.
        for (uint32_t c0 = 0; c0 < m_.corners.size(); c0 += 3) {
            const uint32_t a = vertex(c0), b = vertex(c0 + 1), c = vertex(c0 + 2);
            const Quadric q = face_quadric(pos(b), pos(c), pos(a));
            vertices_[a].q += q, vertices_[b].q += q, vertices_[c].q += q;
            for (uint32_t k = c0; k < c0 + 3; ++k) {
                if (m_.corners[k].opposite != kNone) continue;
                const uint32_t u = vertex(k), v = vertex(next(k)), w = vertex(prev(k));
                const Quadric bq = border_quadric(pos(u), pos(v), pos(w));
                vertices_[u].q += bq, vertices_[v].q += bq;
            }
        }
        for (uint32_t e = 0; e < m_.edges(); ++e) {
            const uint32_t c = m_.edge_corner[e];
            queue_.set(e, cost(vertex(c), vertex(next(c))));
        }
    }

    ProgressiveMesh run(SimplifyReport& report) {
        std::vector<VSplit> collapses;
        // Each collapse removes a vertex. Reserving once avoids regrowing (and first-touching) the
        // array log2(n) times.
        reserve_huge(collapses, vertices_.size());
        const auto start = SteadyClock::now();
        // An edge refused now leaves the queue ("parked") until its neighbourhood changes.
        while (!queue_.empty()) {
            const Edge edge = orient(queue_.pop());
            const uint32_t next_edge = queue_.empty() ? kNone : queue_.top();
            next_ends_ = {kNone, kNone};
            if (next_edge != kNone) __builtin_prefetch(&m_.edge_corner[next_edge]);
            VSplit record;
            const Verdict verdict = check(edge, record);
            if (next_edge != kNone) prefetch_edge(next_edge);
            switch (verdict) {
                case Verdict::ok: break;
                case Verdict::topology: ++report.rejected_by_topology, park(edge); continue;
                case Verdict::geometry: ++report.rejected_by_geometry, park(edge); continue;
            }
            collapse(edge);
            collapses.push_back(record);
        }
        report.collapse_seconds = seconds_since(start);
        report.collapses = collapses.size();
        ProgressiveMesh pm;
        pm.base = extract_mesh(m_, [&](uint32_t v) { return pos(v); });
        std::reverse(collapses.begin(), collapses.end());  // in place: no second copy at the peak
        pm.splits = std::move(collapses);
        return pm;
    }

private:
    enum class Verdict { ok, topology, geometry };

    // All a collapse reads of a vertex, in two cache lines (vertices are visited in random order).
    struct alignas(32) Vertex {
        Quadric q;
        GridPoint p{};
        uint32_t mark = 0;       // check(): neighbour of s in the current link test
        uint32_t parked_at = 0;  // how many of its edges are parked
    };
    static_assert(sizeof(Vertex) == 96, "two cache lines per vertex");

    // A collapse of t into s: the corners of t -> s and s -> t (kNone on the border side).
    struct Edge {
        uint32_t s, t, ts, st;
    };

    static uint32_t next(uint32_t c) { return CornerMesh::next(c); }
    static uint32_t prev(uint32_t c) { return CornerMesh::prev(c); }
    uint32_t vertex(uint32_t c) const { return m_.corners[c].vertex; }
    const GridPoint& pos(uint32_t v) const { return vertices_[v].p; }

    // The merged quadric of edge u-v at u's position and at v's: the cost of the collapse that keeps
    // u and of the one that keeps v (the survivor keeps its own position). The sum commutes exactly,
    // so swapping u and v swaps the two costs and nothing else.
    struct EndCosts {
        double keep_u, keep_v;
    };
    EndCosts end_costs(uint32_t u, uint32_t v) const {
        const Vertex &a = vertices_[u], &b = vertices_[v];
        const Quadric q = a.q + b.q;
        return {q.evaluate(a.p), q.evaluate(b.p)};
    }
    // The edge's priority: its cheaper direction's cost. Not stored: a parked edge's ends have not
    // changed since it was priced (or it would be in the queue), so pricing it again gives the same
    // answer. On a tie either cost will do (equal, or -0 and +0, which the heap orders alike).
    double cost(uint32_t u, uint32_t v) const {
        const EndCosts k = end_costs(u, v);
        return k.keep_u < k.keep_v ? k.keep_u : k.keep_v;
    }
    // Whether the cheaper collapse keeps u; a tie goes to the smaller packed position.
    bool keeps_first(uint32_t u, uint32_t v) const {
        const EndCosts k = end_costs(u, v);
        return k.keep_u != k.keep_v ? k.keep_u < k.keep_v : pack(pos(u)) < pack(pos(v));
    }
    Edge orient(uint32_t e) const {
        const uint32_t c = m_.edge_corner[e], o = m_.corners[c].opposite;
        const uint32_t a = vertex(c), b = vertex(next(c));
        return keeps_first(a, b) ? Edge{a, b, o, c} : Edge{b, a, c, o};
    }

    // The next pop is most likely the top of now (a collapse seldom makes a cheaper edge): its
    // corner is fetched while this collapse is checked, its faces, its ends' records and their
    // corner_of while it is applied, and the first face of each end's fan halfway through that
    // (prefetch_fans), once corner_of has arrived.
    void prefetch_edge(uint32_t e) {
        const uint32_t c = m_.edge_corner[e], o = m_.corners[c].opposite;
        if (o != kNone) __builtin_prefetch(&m_.corners[o]);
        next_ends_ = {vertex(c), vertex(next(c))};
        for (const uint32_t v : next_ends_) {
            const char* record = reinterpret_cast<const char*>(&vertices_[v]);
            __builtin_prefetch(record);
            __builtin_prefetch(record + sizeof(Vertex) - 1);
            __builtin_prefetch(&m_.corner_of[v]);
        }
    }
    void prefetch_fans() const {
        if (next_ends_[0] == kNone) return;
        for (const uint32_t v : next_ends_) {
            const uint32_t c = m_.corner_of[v];
            if (c != kNone) __builtin_prefetch(&m_.corners[c]), __builtin_prefetch(&m_.corners[prev(c)]);
        }
    }

    bool parked(uint32_t e) const { return !queue_.contains(e); }  // any live edge out of the queue
    void park(const Edge& e) { ++vertices_[e.s].parked_at, ++vertices_[e.t].parked_at; }
    void unpark(uint32_t a, uint32_t b) { --vertices_[a].parked_at, --vertices_[b].parked_at; }

    Verdict check(const Edge& e, VSplit& record) {
        const uint32_t s = e.s, t = e.t;
        record.s = pos(s), record.t = pos(t);
        record.has_l = e.ts != kNone;
        record.has_r = e.st != kNone;
        if (record.has_l) record.l = pos(vertex(prev(e.ts)));
        if (record.has_r) record.r = pos(vertex(prev(e.st)));

        // Link condition: s and t share exactly the apexes of the faces on the edge.
        ++epoch_;
        size_t s_degree = 0, t_degree = 0, common = 0;
        // The mark sits in a record's last cache line; a collapse then re-prices every neighbour,
        // reading its quadric from the first line too, so that line is asked for now. It also
        // re-prices or removes every edge met here, so their heap slots are asked for as well.
        const bool s_border = m_.for_each_edge(s, [&](uint32_t x, uint32_t a) {
            __builtin_prefetch(&vertices_[x]);
            queue_.prefetch_slot(a);
            vertices_[x].mark = epoch_;
            ++s_degree;
        });
        const bool t_border = m_.for_each_edge(t, [&](uint32_t x, uint32_t a) {
            __builtin_prefetch(&vertices_[x]);
            queue_.prefetch_slot(a);
            common += x != s && vertices_[x].mark == epoch_;
            ++t_degree;
        });
        if (common != size_t(record.has_l) + size_t(record.has_r)) return Verdict::topology;
        if (record.has_l && record.has_r) {
            if (s_border && t_border) return Verdict::topology;  // would pinch the surface
            if (s_degree == 3 && t_degree == 3 && !s_border && !t_border) return Verdict::topology;  // tetrahedron
        } else {
            // A lone triangle (all three edges on the border) is as coarse as an open part gets.
            const uint32_t inner = record.has_l ? e.ts : e.st;
            if (m_.corners[next(inner)].opposite == kNone && m_.corners[prev(inner)].opposite == kNone)
                return Verdict::topology;
        }

        // Geometry: the faces that move from t to s keep a positive-area normal on the same side.
        const GridPoint& ps = pos(s);
        const GridPoint& pt = pos(t);
        bool flips = false;
        m_.for_each_corner(t, [&](uint32_t c) {
            const uint32_t y = vertex(next(c)), x = vertex(prev(c));  // face (x, t, y)
            if (flips || x == s || y == s) return;
            const I3 xy = isub(pos(y), pos(x));
            const I3 before = icross(isub(pt, pos(x)), xy);
            const I3 after = icross(isub(ps, pos(x)), xy);
            flips = idot(before, after) <= 0;
        });
        return flips ? Verdict::geometry : Verdict::ok;
    }

    // Removes the face of corner c, one of whose edges is the collapsing one, in the direction the
    // face runs it (x -> y, apex z). As CGAL's collapse_edge does, the edge z-x goes and y-z stays;
    // the faces beyond them become twins across it. Returns a live corner leaving s.
    uint32_t remove_face(uint32_t c) {
        const uint32_t gone = prev(c), kept = next(c);
        CornerMesh::Corner &g = m_.corners[gone], &k = m_.corners[kept];
        const uint32_t o_gone = g.opposite, o_kept = k.opposite;
        if (parked(g.edge)) unpark(g.vertex, vertex(c));
        queue_.remove(g.edge);
        if (o_gone != kNone) m_.corners[o_gone].opposite = o_kept, m_.corners[o_gone].edge = k.edge;
        if (o_kept != kNone) m_.corners[o_kept].opposite = o_gone;
        m_.edge_corner[k.edge] = o_gone != kNone ? o_gone : o_kept;
        // The apex z keeps a corner; of x and y (s and t, renamed to s) so does s.
        m_.corner_of[g.vertex] = o_kept != kNone ? o_kept : next(o_gone);
        m_.corners[c].vertex = g.vertex = k.vertex = kNone;
        return o_gone != kNone ? o_gone : next(o_kept);
    }

    void collapse(const Edge& e) {
        const uint32_t s = e.s, t = e.t;
        m_.for_each_corner(t, [&](uint32_t c) { m_.corners[c].vertex = s; });
        Vertex &vs = vertices_[s], &vt = vertices_[t];
        vs.parked_at += vt.parked_at;  // t's edges are s's now
        // Face t -> s -> l keeps s-l; face s -> t -> r keeps t-r (which becomes s-r) — see remove_face.
        uint32_t leaving_s = kNone;
        if (e.ts != kNone) leaving_s = remove_face(e.ts);
        if (e.st != kNone) leaving_s = remove_face(e.st);
        m_.corner_of[s] = leaving_s;
        m_.corner_of[t] = kNone;
        vs.q = vs.q + vt.q;
        prefetch_fans();

        m_.for_each_edge(s, [&](uint32_t x, uint32_t a) {
            if (parked(a)) unpark(s, x);
            queue_.set(a, cost(s, x));
        });
        // Edges refused before may have become valid now that the neighbourhood changed: those at
        // s's neighbours go back in the queue. The counts spare walking the 2-ring when there are none.
        m_.for_each_edge(s, [&](uint32_t x, uint32_t) {
            if (vertices_[x].parked_at == 0) return;
            m_.for_each_edge(x, [&](uint32_t y, uint32_t b) {
                if (!parked(b)) return;
                unpark(x, y);
                queue_.set(b, cost(x, y));
            });
        });
    }

    CornerMesh m_;
    HugeVector<Vertex> vertices_;
    uint32_t epoch_ = 0;
    std::array<uint32_t, 2> next_ends_{kNone, kNone};  // of the edge prefetch_edge() was given
    IndexedHeap queue_;
};

}  // namespace

ProgressiveMesh simplify_fast(const QuantizedMesh& mesh, SimplifyReport& report) {
    const auto start = SteadyClock::now();
    FastSimplifier simplifier(mesh);
    report.setup_seconds = seconds_since(start);
    return simplifier.run(report);
}

}  // namespace pmtok
