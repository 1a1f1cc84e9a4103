// Face removal that makes a mesh an orientable manifold; see topology.hpp.
#include <algorithm>

#include "prepare/topology.hpp"

namespace pmtok::topology {
namespace {

inline uint32_t tail(const std::vector<Triangle>& f, uint32_t h) { return f[h / 3][h % 3]; }
inline uint32_t head(const std::vector<Triangle>& f, uint32_t h) { return f[h / 3][(h % 3 + 1) % 3]; }

void compact(std::vector<Triangle>& faces, const std::vector<uint8_t>& removed) {
    size_t kept = 0;
    for (size_t f = 0; f < faces.size(); ++f)
        if (!removed[f]) faces[kept++] = faces[f];
    faces.resize(kept);
}

// Keeps two faces per edge, preferring a pair that traverses it in opposite directions.
size_t fix_edges(std::vector<Triangle>& faces) {
    const uint32_t n = uint32_t(faces.size() * 3);
    std::vector<std::pair<uint64_t, uint32_t>> keyed(n);
    for (uint32_t h = 0; h < n; ++h) {
        const uint32_t a = std::min(tail(faces, h), head(faces, h)), b = std::max(tail(faces, h), head(faces, h));
        keyed[h] = {(uint64_t(a) << 32) | b, h};
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<uint8_t> removed(faces.size(), 0);
    size_t count = 0;
    for (uint32_t i = 0; i < n;) {
        uint32_t j = i + 1;
        while (j < n && keyed[j].first == keyed[i].first) ++j;
        // Among the faces still present on this edge, keep the first and its best partner.
        std::vector<uint32_t> live;
        for (uint32_t k = i; k < j; ++k)
            if (!removed[keyed[k].second / 3]) live.push_back(keyed[k].second);
        if (live.size() > 2) {
            uint32_t partner = live[1];
            for (size_t k = 1; k < live.size(); ++k)
                if (tail(faces, live[k]) != tail(faces, live[0])) {
                    partner = live[k];
                    break;
                }
            for (uint32_t h : live)
                if (h != live[0] && h != partner) removed[h / 3] = 1, ++count;
        }
        i = j;
    }
    compact(faces, removed);
    return count;
}

// Keeps the largest fan at each vertex with several.
size_t fix_vertices(std::vector<Triangle>& faces, size_t vertex_count) {
    Adjacency adj;
    build_adjacency(faces, adj, nullptr, nullptr);  // edges are manifold after fix_edges
    std::vector<std::vector<uint32_t>> corners(vertex_count);
    for (uint32_t h = 0; h < faces.size() * 3; ++h) corners[tail(faces, h)].push_back(h);
    std::vector<uint8_t> removed(faces.size(), 0);
    std::vector<uint32_t> seen_at(faces.size(), kNone);  // the vertex whose fans labelled the face
    size_t count = 0;
    for (uint32_t v = 0; v < vertex_count; ++v) {
        if (corners[v].size() < 2) continue;
        // Label the fans around v by walking across shared edges (orientation may be mixed).
        std::vector<std::vector<uint32_t>> fans;
        for (uint32_t h0 : corners[v]) {
            if (seen_at[h0 / 3] == v) continue;
            std::vector<uint32_t> fan{h0 / 3};
            seen_at[h0 / 3] = v;
            for (int dir = 0; dir < 2; ++dir) {
                uint32_t face = h0 / 3, c = h0 % 3;
                uint32_t exit = dir == 0 ? 3 * face + c : 3 * face + (c + 2) % 3;
                while (adj.opposite[exit] != kNone) {
                    const uint32_t across = adj.opposite[exit];
                    face = across / 3;
                    if (seen_at[face] == v) break;
                    seen_at[face] = v;
                    fan.push_back(face);
                    uint32_t k = 0;
                    while (faces[face][k] != v) ++k;
                    const uint32_t a = 3 * face + k, b = 3 * face + (k + 2) % 3;
                    exit = (across == a) ? b : a;
                }
            }
            fans.push_back(std::move(fan));
        }
        if (fans.size() < 2) continue;
        size_t best = 0;
        for (size_t i = 1; i < fans.size(); ++i)
            if (fans[i].size() > fans[best].size()) best = i;
        for (size_t i = 0; i < fans.size(); ++i)
            if (i != best)
                for (uint32_t f : fans[i])
                    if (!removed[f]) removed[f] = 1, ++count;
    }
    compact(faces, removed);
    return count;
}

// Orients faces breadth-first and drops each face that conflicts with an oriented neighbour.
size_t fix_orientation(std::vector<Triangle>& faces) {
    Adjacency adj;
    build_adjacency(faces, adj, nullptr, nullptr);
    std::vector<int8_t> flip(faces.size(), -1);
    std::vector<uint8_t> removed(faces.size(), 0);
    std::vector<uint32_t> queue;
    size_t count = 0;
    for (uint32_t seed = 0; seed < faces.size(); ++seed) {
        if (flip[seed] >= 0) continue;
        flip[seed] = 0;
        queue.assign(1, seed);
        for (size_t qi = 0; qi < queue.size(); ++qi) {
            const uint32_t f = queue[qi];
            if (removed[f]) continue;
            for (uint32_t c = 0; c < 3; ++c) {
                const uint32_t h = 3 * f + c, o = adj.opposite[h];
                if (o == kNone || removed[o / 3]) continue;
                const int8_t need = int8_t(flip[f] ^ (tail(faces, h) == tail(faces, o) ? 1 : 0));
                if (flip[o / 3] < 0) {
                    flip[o / 3] = need;
                    queue.push_back(o / 3);
                } else if (flip[o / 3] != need) {
                    removed[f] = 1, ++count;
                    break;
                }
            }
        }
    }
    compact(faces, removed);
    return count;
}

}  // namespace

size_t repair(std::vector<Triangle>& faces, size_t vertex_count) {
    size_t total = 0;
    for (int round = 0; round < 64; ++round) {
        const size_t removed = fix_edges(faces) + fix_vertices(faces, vertex_count) + fix_orientation(faces);
        total += removed;
        if (removed == 0) break;
    }
    return total;
}

}  // namespace pmtok::topology
