#include "progressive/corner_mesh.hpp"

#include "pmtok/error.hpp"
#include "util/flat_map.hpp"

namespace pmtok {
namespace {

[[noreturn]] void not_manifold(const std::string& why) {
    throw Error(ErrorKind::invalid_argument, "simplify needs an oriented manifold mesh: " + why);
}

}  // namespace

// Checks unique positions, valid indices, no degenerate face, each directed edge used once, one
// fan per vertex (the preconditions of simplify()). Twins are found by scanning the few corners that
// leave a vertex, grouped by a counting sort: no hashing of edges.
CornerMesh build_corner_mesh(const QuantizedMesh& mesh) {
    const size_t nv = mesh.positions.size(), nf = mesh.faces.size(), nc = 3 * nf;
    CornerMesh m;
    m.bins = mesh.bins;
    {
        FlatMap64<uint8_t> seen(nv);
        for (const GridPoint& p : mesh.positions)
            if (!seen.insert(pack(p), 1).second) not_manifold("two vertices share a position");
    }
    m.corners.assign(nc, {CornerMesh::kNone, CornerMesh::kNone, CornerMesh::kNone});
    HugeVector<uint32_t> start(nv + 1, 0);  // corners leaving v: leaving[start[v] .. start[v + 1])
    for (size_t f = 0; f < nf; ++f) {
        const Triangle& t = mesh.faces[f];
        for (uint32_t v : t)
            if (v >= nv) not_manifold("a face uses a vertex index out of range");
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) not_manifold("a face repeats a vertex");
        for (uint32_t i = 0; i < 3; ++i) m.corners[3 * f + i].vertex = t[i], ++start[t[i] + 1];
    }
    for (size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
    struct Leaving {
        uint32_t to, corner;
    };
    HugeVector<Leaving> leaving(nc);  // the target next to the corner: a scan reads one array
    {
        HugeVector<uint32_t> fill(start.begin(), start.end() - 1);
        for (uint32_t c = 0; c < nc; ++c)
            leaving[fill[m.corners[c].vertex]++] = {m.corners[CornerMesh::next(c)].vertex, c};
    }
    m.corner_of.assign(nv, CornerMesh::kNone);
    m.edge_corner.reserve(nf * 3 / 2 + 3);
    auto corner_from = [&](uint32_t a, uint32_t b, uint32_t skip) {  // a corner a -> b other than skip
        for (uint32_t k = start[a]; k < start[a + 1]; ++k)
            if (leaving[k].to == b && leaving[k].corner != skip) return leaving[k].corner;
        return CornerMesh::kNone;
    };
    for (uint32_t c = 0; c < nc; ++c) {
        const uint32_t a = m.corners[c].vertex, b = m.corners[CornerMesh::next(c)].vertex;
        if (corner_from(a, b, c) != CornerMesh::kNone)
            not_manifold("an edge is used twice in one direction (non-manifold or inconsistently oriented)");
        m.corner_of[a] = c;
        const uint32_t twin = corner_from(b, a, CornerMesh::kNone);
        m.corners[c].opposite = twin;
        if (twin < c) {
            m.corners[c].edge = m.corners[twin].edge;
        } else {
            m.corners[c].edge = uint32_t(m.edge_corner.size());
            m.edge_corner.push_back(c);  // the edge's first use gives its direction
        }
    }
    // Each border vertex starts exactly one border halfedge in a manifold (the twin of a lone corner).
    {
        HugeVector<uint8_t> border_starts(nv, 0);
        for (uint32_t c = 0; c < nc; ++c) {
            if (m.corners[c].opposite != CornerMesh::kNone) continue;
            if (border_starts[m.corners[CornerMesh::next(c)].vertex]++)
                not_manifold("a vertex where two boundaries meet (bow-tie)");
        }
    }
    // One fan per vertex: circulating must meet every face of the vertex.
    for (uint32_t v = 0; v < nv; ++v) {
        if (start[v] == start[v + 1]) not_manifold("a vertex no face uses");
        uint32_t met = 0;
        m.for_each_corner(v, [&](uint32_t) { ++met; });
        if (met != start[v + 1] - start[v]) not_manifold("the faces around a vertex form more than one fan");
    }
    return m;
}

}  // namespace pmtok
