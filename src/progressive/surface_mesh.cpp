#include "progressive/surface_mesh.hpp"

#include "pmtok/error.hpp"
#include "util/flat_map.hpp"

namespace pmtok {
namespace {

[[noreturn]] void not_manifold(const std::string& why) {
    throw Error(ErrorKind::invalid_argument, "simplify needs an oriented manifold mesh: " + why);
}
inline uint64_t directed(uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; }

}  // namespace

// Links halfedges directly from the face list (CGAL's generic add_face spends most of its time on
// cases a valid manifold never has), checking every precondition of simplify() on the way: unique
// positions, valid indices, no degenerate face, each directed edge used once, one fan per vertex.
SurfaceMesh build_surface_mesh(const QuantizedMesh& mesh) {
    const size_t nv = mesh.positions.size(), nf = mesh.faces.size();
    SurfaceMesh sm;
    sm.reserve(SurfaceMesh::size_type(nv), SurfaceMesh::size_type(nf * 3 / 2 + 3), SurfaceMesh::size_type(nf));
    {
        FlatMap64<uint8_t> seen(nv);
        for (const GridPoint& p : mesh.positions) {
            if (!seen.insert(pack(p), 1).second) not_manifold("two vertices share a position");
            sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2]));
        }
    }
    FlatMap64<uint32_t> halfedge_of(nf * 3);
    std::vector<uint32_t> face_count(nv, 0);
    for (const Triangle& t : mesh.faces) {
        for (uint32_t v : t)
            if (v >= nv) not_manifold("a face uses a vertex index out of range");
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) not_manifold("a face repeats a vertex");
        const FaceIndex f = sm.add_face();
        HalfedgeIndex h[3];
        for (int i = 0; i < 3; ++i) {
            const uint32_t a = t[i], b = t[(i + 1) % 3];
            if (halfedge_of.find(directed(a, b)))
                not_manifold("an edge is used twice in one direction (non-manifold or inconsistently oriented)");
            const uint32_t* back = halfedge_of.find(directed(b, a));
            h[i] = back ? sm.opposite(HalfedgeIndex(*back)) : sm.add_edge(VertexIndex(a), VertexIndex(b));
            halfedge_of.insert(directed(a, b), uint32_t(h[i]));
            ++face_count[a];
        }
        for (int i = 0; i < 3; ++i) {
            sm.set_face(h[i], f);
            sm.set_next(h[i], h[(i + 1) % 3]);
            sm.set_halfedge(sm.target(h[i]), h[i]);
        }
        sm.set_halfedge(f, h[0]);
    }
    // Close the border: each border vertex starts exactly one border halfedge in a manifold.
    std::vector<uint32_t> border_from(nv, ~uint32_t(0));
    for (HalfedgeIndex h : sm.halfedges()) {
        if (!sm.is_border(h)) continue;
        uint32_t& slot = border_from[sm.source(h)];
        if (slot != ~uint32_t(0)) not_manifold("a vertex where two boundaries meet (bow-tie)");
        slot = uint32_t(h);
    }
    for (HalfedgeIndex h : sm.halfedges()) {
        if (!sm.is_border(h)) continue;
        sm.set_next(h, HalfedgeIndex(border_from[sm.target(h)]));
        sm.set_halfedge(sm.target(h), h);  // CGAL: a border vertex's halfedge is a border halfedge
    }
    // One fan per vertex: circulating must meet every face of the vertex.
    for (VertexIndex v : sm.vertices()) {
        if (face_count[v] == 0) not_manifold("a vertex no face uses");
        uint32_t met = 0;
        for (HalfedgeIndex h : CGAL::halfedges_around_target(sm.halfedge(v), sm)) met += !sm.is_border(h);
        if (met != face_count[v]) not_manifold("the faces around a vertex form more than one fan");
    }
    return sm;
}

QuantizedMesh extract_mesh(const SurfaceMesh& sm, const std::vector<GridPoint>& grid, uint32_t bins) {
    QuantizedMesh out;
    out.bins = bins;
    std::vector<uint32_t> id(sm.num_vertices() + sm.number_of_removed_vertices(), ~uint32_t(0));
    for (VertexIndex v : sm.vertices()) {
        id[v.idx()] = uint32_t(out.positions.size());
        out.positions.push_back(grid[v.idx()]);
    }
    for (FaceIndex f : sm.faces()) {
        const HalfedgeIndex h = sm.halfedge(f);
        out.faces.push_back({id[sm.source(h).idx()], id[sm.target(h).idx()], id[sm.target(sm.next(h)).idx()]});
    }
    return out;
}

}  // namespace pmtok
