// Repair without removing faces: cut at non-manifold elements, then nudge the copies; see topology.hpp.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "prepare/topology.hpp"
#include "util/flat_map.hpp"

namespace pmtok::topology {
namespace {

// Step 4 of cut() repeats at most this often (each round only unglues, so it ends anyway).
constexpr int kMaxCutRounds = 16;

inline uint32_t tail(const std::vector<Triangle>& f, uint32_t h) { return f[h / 3][h % 3]; }
inline uint32_t head(const std::vector<Triangle>& f, uint32_t h) { return f[h / 3][(h % 3 + 1) % 3]; }
inline uint32_t corner_of(const std::vector<Triangle>& f, uint32_t face, uint32_t v) {
    uint32_t c = 0;
    while (f[face][c] != v) ++c;
    return 3 * face + c;
}

struct UnionFind {
    std::vector<uint32_t> parent;
    std::vector<uint8_t> parity;  // relative to the parent (used by the orientation pass only)
    explicit UnionFind(size_t n) : parent(n), parity(n, 0) { std::iota(parent.begin(), parent.end(), 0u); }
    // The root of x; `p` gets x's parity relative to it.
    uint32_t find(uint32_t x, uint8_t* p = nullptr) {
        uint8_t acc = 0;
        uint32_t r = x;
        while (parent[r] != r) acc ^= parity[r], r = parent[r];
        // Path compression keeps parities relative to the new parent (the root).
        uint8_t rest = acc;
        while (parent[x] != r) {
            const uint32_t next = parent[x];
            const uint8_t here = parity[x];
            parent[x] = r, parity[x] = rest;
            rest ^= here;
            x = next;
        }
        if (p) *p = acc;
        return r;
    }
};

using I64 = int64_t;
using I128 = __int128;
using V3 = std::array<I64, 3>;

V3 sub(const GridPoint& a, const GridPoint& b) { return {I64(a[0]) - b[0], I64(a[1]) - b[1], I64(a[2]) - b[2]}; }
V3 cross(const V3& a, const V3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
I128 dot(const V3& a, const V3& b) { return I128(a[0]) * b[0] + I128(a[1]) * b[1] + I128(a[2]) * b[2]; }
V3 normal(const GridPoint& a, const GridPoint& b, const GridPoint& c) { return cross(sub(b, a), sub(c, a)); }

// How flat two faces on edge a-b continue each other: the cosine between their apexes seen
// perpendicular to the edge (-1: one plane, opposite sides), i.e. between the normals e x u and e x w.
// The integer parts are exact and the rest is one product, one square root and one division, so the
// value is the same on every IEEE machine whatever the compiler contracts.
double fold_cosine(const GridPoint& a, const GridPoint& b, const GridPoint& p, const GridPoint& q) {
    const V3 e = sub(b, a), n1 = cross(e, sub(p, a)), n2 = cross(e, sub(q, a));
    const I128 d1 = dot(n1, n1), d2 = dot(n2, n2);
    if (d1 == 0 || d2 == 0) return 0;
    return double(dot(n1, n2)) / std::sqrt(double(d1) * double(d2));
}

}  // namespace

CutResult cut(std::vector<Triangle>& faces, size_t vertex_count, const std::vector<uint32_t>& source,
              const std::vector<GridPoint>& positions) {
    CutResult out;
    const uint32_t n = uint32_t(faces.size() * 3);
    // Two corners of one input vertex: the faces were joined there before quantization.
    auto genuine = [&](uint32_t h, uint32_t o) {
        return source[h] == source[o - o % 3 + (o % 3 + 1) % 3] && source[h - h % 3 + (h % 3 + 1) % 3] == source[o];
    };
    auto same_source = [&](uint32_t h, uint32_t o) {  // h and o run the edge the same way
        return source[h] == source[o] && source[h - h % 3 + (h % 3 + 1) % 3] == source[o - o % 3 + (o % 3 + 1) % 3];
    };
    auto joined_in_input = [&](uint32_t h, uint32_t o) {
        return tail(faces, h) == tail(faces, o) ? same_source(h, o) : genuine(h, o);
    };

    // 1. Which faces stay glued along each edge: all pairs of a manifold edge; at an edge with more
    //    faces, greedily the best remaining pair (joined in the input, then opposite directions, then
    //    the flattest), so that e.g. two crossing cards each stay whole.
    std::vector<std::pair<uint64_t, uint32_t>> keyed(n);
    for (uint32_t h = 0; h < n; ++h) {
        const uint32_t a = std::min(tail(faces, h), head(faces, h)), b = std::max(tail(faces, h), head(faces, h));
        keyed[h] = {(uint64_t(a) << 32) | b, h};
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<std::pair<uint32_t, uint32_t>> glued;  // half-edge pairs
    std::vector<uint32_t> live;
    for (uint32_t i = 0; i < n;) {
        uint32_t j = i + 1;
        while (j < n && keyed[j].first == keyed[i].first) ++j;
        if (j - i == 2) {
            glued.push_back({keyed[i].second, keyed[i + 1].second});
        } else if (j - i > 2) {
            live.clear();
            for (uint32_t k = i; k < j; ++k) live.push_back(keyed[k].second);
            const GridPoint& a = positions[uint32_t(keyed[i].first >> 32)];
            const GridPoint& b = positions[uint32_t(keyed[i].first)];
            auto apex = [&](uint32_t h) -> const GridPoint& { return positions[faces[h / 3][(h % 3 + 2) % 3]]; };
            while (live.size() >= 2) {
                size_t bi = 0, bj = 1;
                int best_rank = -1;
                double best_cos = 2;
                for (size_t x = 0; x < live.size(); ++x)
                    for (size_t y = x + 1; y < live.size(); ++y) {
                        const uint32_t h = live[x], o = live[y];
                        const int rank = 2 * joined_in_input(h, o) + (tail(faces, h) != tail(faces, o));
                        const double c = fold_cosine(a, b, apex(h), apex(o));
                        if (rank > best_rank || (rank == best_rank && c < best_cos)) {
                            best_rank = rank, best_cos = c, bi = x, bj = y;
                        }
                    }
                glued.push_back({live[bi], live[bj]});
                live.erase(live.begin() + long(bj));
                live.erase(live.begin() + long(bi));
            }
            out.edges_cut += (j - i + 1) / 2 - 1;  // every sheet beyond the first
        }
        i = j;
    }

    // 2. Orientation: union faces with the parity their shared edge demands (same direction: one of
    //    them flips). A glue that closes a conflicting cycle is cut. Edges joined in the input go
    //    first, so cuts fall preferably where quantization merged separate vertices.
    std::stable_partition(glued.begin(), glued.end(),
                          [&](const std::pair<uint32_t, uint32_t>& g) { return joined_in_input(g.first, g.second); });
    {
        UnionFind uf(faces.size());
        size_t kept = 0;
        for (const auto& [h, o] : glued) {
            const uint8_t need = tail(faces, h) == tail(faces, o) ? 1 : 0;
            uint8_t ph, po;
            const uint32_t rh = uf.find(h / 3, &ph), ro = uf.find(o / 3, &po);
            if (rh == ro) {
                if ((ph ^ po) != need) {
                    ++out.edges_cut;
                    continue;
                }
            } else {
                uf.parent[ro] = rh;
                uf.parity[ro] = uint8_t(ph ^ po ^ need);
            }
            glued[kept++] = {h, o};
        }
        glued.resize(kept);
    }

    std::vector<uint32_t> partner(n, kNone);
    for (const auto& [h, o] : glued) partner[h] = o, partner[o] = h;

    // 3. Fans: corners at one vertex join across each glued edge. Every group of corners beyond the
    //    largest (ties: the first met) gets its own copy of the vertex.
    const std::vector<Triangle> input = faces;
    auto split = [&] {
        faces = input;
        out.copy_of.clear();
        UnionFind fans(n);
        auto join = [&](uint32_t a, uint32_t b) {
            const uint32_t ra = fans.find(a), rb = fans.find(b);
            if (ra != rb) fans.parent[std::max(ra, rb)] = std::min(ra, rb);
        };
        for (uint32_t h = 0; h < n; ++h) {
            const uint32_t o = partner[h];
            if (o == kNone || o < h) continue;
            join(h, corner_of(faces, o / 3, tail(faces, h)));
            join(3 * (h / 3) + (h % 3 + 1) % 3, corner_of(faces, o / 3, head(faces, h)));
        }
        std::vector<uint32_t> size(n, 0), best(vertex_count, kNone), vertex_of(n, kNone), root(n);
        for (uint32_t k = 0; k < n; ++k) ++size[root[k] = fans.find(k)];
        for (uint32_t k = 0; k < n; ++k) {
            uint32_t& b = best[faces[k / 3][k % 3]];
            if (b == kNone || size[root[k]] > size[b]) b = root[k];
        }
        uint32_t next = uint32_t(vertex_count);
        for (uint32_t k = 0; k < n; ++k) {
            uint32_t& v = faces[k / 3][k % 3];
            uint32_t& id = vertex_of[root[k]];
            if (id == kNone) {
                if (root[k] == best[v]) {
                    id = v;
                } else {
                    id = next++;
                    out.copy_of.push_back(v);
                }
            }
            v = id;
        }
    };

    // 4. A fan can reach round to a face cut off an edge (or unglued for orientation) at both of the
    //    edge's ends, which then still share it. Such an edge keeps its first glued pair (else its
    //    first face); every other face there is unglued from its other edge at the edge's lower end,
    //    which gives it (with its sheet) a vertex of its own there next time. Until nothing changes.
    for (int round = 0;; ++round) {
        split();
        if (round == kMaxCutRounds) break;
        for (uint32_t h = 0; h < n; ++h) {
            const uint32_t a = std::min(tail(faces, h), head(faces, h)), b = std::max(tail(faces, h), head(faces, h));
            keyed[h] = {(uint64_t(a) << 32) | b, h};
        }
        std::sort(keyed.begin(), keyed.end());
        bool changed = false;
        for (uint32_t i = 0; i < n;) {
            uint32_t j = i + 1;
            while (j < n && keyed[j].first == keyed[i].first) ++j;
            if (j - i == 1 || (j - i == 2 && partner[keyed[i].second] == keyed[i + 1].second)) {
                i = j;
                continue;
            }
            uint32_t kept = keyed[i].second;
            for (uint32_t k = i; k < j; ++k) {
                const uint32_t o = partner[keyed[k].second];
                if (o != kNone && std::find_if(keyed.begin() + i, keyed.begin() + j,
                                               [&](const auto& e) { return e.second == o; }) != keyed.begin() + j) {
                    kept = keyed[k].second;
                    break;
                }
            }
            const uint32_t low = uint32_t(keyed[i].first >> 32);
            for (uint32_t k = i; k < j; ++k) {
                const uint32_t h = keyed[k].second;
                if (h == kept || h == partner[kept]) continue;
                // The face's other half-edge at `low`: entering it if h leaves it, else leaving it.
                const uint32_t spoke =
                    tail(faces, h) == low ? 3 * (h / 3) + (h % 3 + 2) % 3 : 3 * (h / 3) + (h % 3 + 1) % 3;
                const uint32_t o = partner[spoke];
                if (o == kNone) continue;
                partner[spoke] = partner[o] = kNone;
                ++out.edges_cut;
                changed = true;
            }
            i = j;
        }
        if (!changed) break;
    }
    return out;
}

std::vector<std::array<int, 3>> nudge_offsets(int d) {
    std::vector<std::array<int, 3>> ring;
    for (int x = -d; x <= d; ++x)
        for (int y = -d; y <= d; ++y)
            for (int z = -d; z <= d; ++z)
                if (std::max({std::abs(x), std::abs(y), std::abs(z)}) == d) ring.push_back({x, y, z});
    return ring;
}

NudgeResult nudge(std::vector<GridPoint>& positions, const std::vector<Triangle>& faces,
                  const std::vector<uint32_t>& copy_of, uint32_t bins, int max_distance) {
    NudgeResult out;
    const size_t nv = positions.size(), first_copy = nv - copy_of.size();
    std::vector<std::vector<uint32_t>> incident(nv);
    // Per vertex, the sum over its faces of (other corner - vertex): where its faces lie.
    std::vector<V3> toward(nv, V3{0, 0, 0});
    for (uint32_t f = 0; f < faces.size(); ++f)
        for (int c = 0; c < 3; ++c) {
            const uint32_t v = faces[f][c];
            incident[v].push_back(f);
            for (int k = 1; k < 3; ++k)
                for (int i = 0; i < 3; ++i)
                    toward[v][i] += I64(positions[faces[f][(c + k) % 3]][i]) - I64(positions[v][i]);
        }
    // Per original, the same over it and all its copies, so each can move away from the rest.
    std::vector<V3> group(toward.begin(), toward.begin() + long(first_copy));
    std::vector<I64> group_count(first_copy);
    for (size_t v = 0; v < first_copy; ++v) group_count[v] = I64(incident[v].size());
    for (size_t k = 0; k < copy_of.size(); ++k) {
        for (int i = 0; i < 3; ++i) group[copy_of[k]][i] += toward[first_copy + k][i];
        group_count[copy_of[k]] += I64(incident[first_copy + k].size());
    }
    FlatMap64<uint32_t> taken(nv);
    for (uint32_t v = 0; v < first_copy; ++v)
        if (!incident[v].empty()) taken.insert(pack(positions[v]), v);
    const std::vector<GridPoint> start = positions;  // normals are judged against these
    std::vector<std::vector<std::array<int, 3>>> rings(size_t(max_distance) + 1);
    for (int d = 1; d <= max_distance; ++d) rings[size_t(d)] = nudge_offsets(d);

    struct Candidate {
        std::array<int, 3> o;
        I64 s;      // offset . direction
        I128 tilt;  // sum over the vertex's faces of (offset . normal)^2: leaving their planes
        I64 len;    // |offset|^2
    };
    std::vector<Candidate> cand;
    std::vector<V3> normals;
    // Moves v (at its original's position, which stays taken) to the best qualifying cell at
    // distance d.
    auto place = [&](uint32_t v, uint32_t original, int d) {
        const std::vector<uint32_t>& around = incident[v];
        const GridPoint p = positions[v];
        // Toward v's own faces and away from those of the other vertices at p: the mean direction of
        // the one minus that of the other (scaled by both face counts, to stay exact).
        const V3& own = toward[v];
        const I64 n_own = I64(around.size()), n_rest = group_count[original] - n_own;
        V3 dir = own;
        if (n_rest > 0)
            for (int i = 0; i < 3; ++i) dir[i] = own[i] * n_rest - (group[original][i] - own[i]) * n_own;
        normals.clear();
        for (uint32_t f : around) normals.push_back(normal(start[faces[f][0]], start[faces[f][1]], start[faces[f][2]]));
        {
            cand.clear();
            for (const auto& o : rings[size_t(d)]) {
                const V3 ov{o[0], o[1], o[2]};
                I128 tilt = 0;
                for (const V3& n : normals) {
                    const I128 t = dot(ov, n);
                    tilt += t * t;
                }
                cand.push_back({o, I64(dot(ov, dir)), tilt, I64(dot(ov, ov))});
            }
            // By cosine to the direction (exactly: sign, then s^2 / len), then staying in the faces'
            // planes (tilt / len), then nearer, then by offset: a total order.
            std::sort(cand.begin(), cand.end(), [](const Candidate& a, const Candidate& b) {
                const int sa = (a.s > 0) - (a.s < 0), sb = (b.s > 0) - (b.s < 0);
                if (sa != sb) return sa > sb;
                const I128 l = I128(a.s) * a.s * b.len, r = I128(b.s) * b.s * a.len;
                if (l != r) return sa > 0 ? l > r : l < r;
                const I128 ta = a.tilt * b.len, tb = b.tilt * a.len;
                if (ta != tb) return ta < tb;
                if (a.len != b.len) return a.len < b.len;
                return a.o < b.o;
            });
            for (const Candidate& c : cand) {
                GridPoint q;
                bool inside = true;
                for (int i = 0; i < 3; ++i) {
                    const long x = long(p[i]) + c.o[i];
                    inside = inside && x >= 0 && x < long(bins);
                    q[i] = uint16_t(x);
                }
                if (!inside || taken.find(pack(q))) continue;
                bool ok = true;
                for (size_t k = 0; k < around.size() && ok; ++k) {
                    const Triangle& t = faces[around[k]];
                    GridPoint now[3];
                    for (int i = 0; i < 3; ++i) now[i] = t[i] == v ? q : positions[t[i]];
                    // A face flat before has no orientation to keep; any other must keep it.
                    ok = normals[k] == V3{0, 0, 0} || dot(normal(now[0], now[1], now[2]), normals[k]) > 0;
                }
                if (!ok) continue;
                positions[v] = q;
                taken.insert(pack(q), v);
                ++out.moved;
                if (d > 1) ++out.far;
                out.max_displacement = std::max(out.max_displacement, size_t(d));
                return true;
            }
        }
        return false;
    };
    // Ring by ring, so that no copy takes a farther cell before every copy had its chance nearer.
    // A copy that cannot move may stay if its original (not moved yet) can move instead.
    std::vector<uint32_t> waiting;
    for (uint32_t v = uint32_t(first_copy); v < nv; ++v)
        if (!incident[v].empty()) waiting.push_back(v);
    for (int d = 1; d <= max_distance && !waiting.empty(); ++d) {
        size_t left = 0;
        for (uint32_t v : waiting) {
            const uint32_t o = copy_of[v - first_copy];
            if (!place(v, o, d) && !(!incident[o].empty() && positions[o] == start[o] && place(o, o, d)))
                waiting[left++] = v;
        }
        waiting.resize(left);
    }
    out.stuck = waiting;
    out.ok = out.stuck.empty();
    if (!out.ok)
        out.detail = std::to_string(out.stuck.size()) + " copies (the first at " + describe(start[out.stuck[0]]) +
                     ") find no free grid cell within " + std::to_string(max_distance) +
                     " that keeps their faces oriented";
    return out;
}

}  // namespace pmtok::topology
