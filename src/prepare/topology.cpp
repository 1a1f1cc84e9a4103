#include "prepare/topology.hpp"

#include <algorithm>

#include "util/flat_map.hpp"

namespace pmtok::topology {
namespace {

inline uint32_t head(const std::vector<Triangle>& f, uint32_t h) { return f[h / 3][(h % 3 + 1) % 3]; }
inline uint32_t tail(const std::vector<Triangle>& f, uint32_t h) { return f[h / 3][h % 3]; }

std::string describe_vertex(uint32_t v, const std::vector<GridPoint>* positions) {
    if (positions && v < positions->size()) return describe((*positions)[v]);
    return "vertex " + std::to_string(v);
}

}  // namespace

std::string describe(const GridPoint& p) {
    return "(" + std::to_string(p[0]) + "," + std::to_string(p[1]) + "," + std::to_string(p[2]) + ")";
}

Rejection build_adjacency(const std::vector<Triangle>& faces, Adjacency& adj, const std::vector<GridPoint>* positions,
                          std::string* detail) {
    const uint32_t n = uint32_t(faces.size() * 3);
    // Sorting (edge key, half-edge) groups the half-edges of each undirected edge together.
    std::vector<std::pair<uint64_t, uint32_t>> keyed(n);
    for (uint32_t h = 0; h < n; ++h) {
        uint32_t a = tail(faces, h), b = head(faces, h);
        if (a > b) std::swap(a, b);
        keyed[h] = {(uint64_t(a) << 32) | b, h};
    }
    std::sort(keyed.begin(), keyed.end());
    adj.opposite.assign(n, kNone);
    adj.edges = adj.boundary_edges = 0;
    for (uint32_t i = 0; i < n;) {
        uint32_t j = i + 1;
        while (j < n && keyed[j].first == keyed[i].first) ++j;
        ++adj.edges;
        if (j - i == 1) {
            ++adj.boundary_edges;
        } else if (j - i == 2) {
            adj.opposite[keyed[i].second] = keyed[i + 1].second;
            adj.opposite[keyed[i + 1].second] = keyed[i].second;
        } else {
            if (detail)
                *detail = "edge " + describe_vertex(uint32_t(keyed[i].first >> 32), positions) + "-" +
                          describe_vertex(uint32_t(keyed[i].first), positions) + " has " + std::to_string(j - i) +
                          " faces";
            return Rejection::non_manifold_edge;
        }
        i = j;
    }
    return Rejection::none;
}

Rejection check_vertex_fans(const std::vector<Triangle>& faces, size_t vertex_count, const Adjacency& adj,
                            const std::vector<GridPoint>* positions, std::string* detail) {
    std::vector<uint32_t> incident(vertex_count, 0), first(vertex_count, kNone);
    for (uint32_t h = 0; h < faces.size() * 3; ++h) {
        const uint32_t v = tail(faces, h);
        if (incident[v]++ == 0) first[v] = h;
    }
    // Walk around each vertex across shared edges, starting from one of its corners; a single fan is
    // reached entirely. Orientation may be mixed, so track the edge we entered by, not next/prev.
    for (uint32_t v = 0; v < vertex_count; ++v) {
        if (incident[v] == 0) continue;
        uint32_t seen = 1;
        const uint32_t start_face = first[v] / 3;
        for (int direction = 0; direction < 2; ++direction) {
            uint32_t face = start_face, corner = first[v] % 3;
            // The two half-edges of `face` at v: (corner) leaves v, (corner + 2) enters v.
            uint32_t exit = direction == 0 ? 3 * face + corner : 3 * face + (corner + 2) % 3;
            bool closed = false;
            while (true) {
                const uint32_t across = adj.opposite[exit];
                if (across == kNone) break;
                face = across / 3;
                if (face == start_face) {
                    closed = true;
                    break;
                }
                ++seen;
                uint32_t c = 0;
                while (faces[face][c] != v) ++c;
                const uint32_t a = 3 * face + c, b = 3 * face + (c + 2) % 3;
                exit = (across == a) ? b : a;
            }
            if (closed) break;
        }
        if (seen != incident[v]) {
            if (detail)
                *detail = "vertex " + describe_vertex(v, positions) + ": its " + std::to_string(incident[v]) +
                          " faces form more than one fan";
            return Rejection::non_manifold_vertex;
        }
    }
    return Rejection::none;
}

Rejection orient(std::vector<Triangle>& faces, Adjacency& adj, size_t* flipped, size_t* components,
                 const std::vector<GridPoint>* positions, std::string* detail) {
    const uint32_t nf = uint32_t(faces.size());
    std::vector<int8_t> flip(nf, -1);
    std::vector<uint32_t> members, stack;
    size_t total_flipped = 0, count = 0;
    std::vector<uint8_t> reverse(nf, 0);
    for (uint32_t seed = 0; seed < nf; ++seed) {
        if (flip[seed] >= 0) continue;
        ++count;
        members.clear();
        stack.assign(1, seed);
        flip[seed] = 0;
        while (!stack.empty()) {
            const uint32_t f = stack.back();
            stack.pop_back();
            members.push_back(f);
            for (uint32_t c = 0; c < 3; ++c) {
                const uint32_t h = 3 * f + c, o = adj.opposite[h];
                if (o == kNone) continue;
                const uint32_t g = o / 3;
                // Same direction on the shared edge means one of the two must be reversed.
                const int8_t need = int8_t(flip[f] ^ (tail(faces, h) == tail(faces, o) ? 1 : 0));
                if (flip[g] < 0) {
                    flip[g] = need;
                    stack.push_back(g);
                } else if (flip[g] != need) {
                    if (detail)
                        *detail = "component containing edge " + describe_vertex(tail(faces, h), positions) + "-" +
                                  describe_vertex(head(faces, h), positions) + " cannot be oriented";
                    return Rejection::non_orientable;
                }
            }
        }
        size_t ones = 0;
        for (uint32_t f : members) ones += flip[f];
        const bool invert = ones * 2 > members.size();
        for (uint32_t f : members) {
            reverse[f] = uint8_t(flip[f] ^ (invert ? 1 : 0));
            total_flipped += reverse[f];
        }
    }
    if (total_flipped) {
        // (a, b, c) -> (a, c, b): half-edge 0 (a->b) becomes a->c, i.e. old corner 2 reversed, etc.
        // Rebuilding the pairing is simpler and as fast as remapping it.
        for (uint32_t f = 0; f < nf; ++f)
            if (reverse[f]) std::swap(faces[f][1], faces[f][2]);
        build_adjacency(faces, adj, nullptr, nullptr);
    }
    if (flipped) *flipped = total_flipped;
    if (components) *components = count;
    return Rejection::none;
}

bool is_consistently_oriented(const std::vector<Triangle>& faces, const Adjacency& adj) {
    for (uint32_t h = 0; h < adj.opposite.size(); ++h) {
        const uint32_t o = adj.opposite[h];
        if (o != kNone && tail(faces, h) == tail(faces, o)) return false;
    }
    return true;
}

size_t count_boundary_loops(const std::vector<Triangle>& faces, const Adjacency& adj) {
    // In an oriented manifold every boundary vertex starts exactly one boundary half-edge.
    FlatMap64<uint32_t> leaving(adj.boundary_edges);
    for (uint32_t h = 0; h < adj.opposite.size(); ++h)
        if (adj.opposite[h] == kNone) leaving.insert(tail(faces, h), h);
    std::vector<uint8_t> done(adj.opposite.size(), 0);
    size_t loops = 0;
    for (uint32_t h = 0; h < adj.opposite.size(); ++h) {
        if (adj.opposite[h] != kNone || done[h]) continue;
        ++loops;
        for (uint32_t e = h; !done[e];) {
            done[e] = 1;
            const uint32_t* next = leaving.find(head(faces, e));
            if (!next) break;
            e = *next;
        }
    }
    return loops;
}

}  // namespace pmtok::topology
