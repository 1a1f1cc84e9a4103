#include "progressive/surface_mesh.hpp"

#include "progressive/corner_mesh.hpp"

namespace pmtok {

// Links halfedges directly from the checked corner table (CGAL's generic add_face spends most of its
// time on cases a valid manifold never has). Edge e's halfedge 2e runs the way the edge's first face
// uses it, and a vertex's halfedge is the last one into it (a border one if any), as add_face would.
SurfaceMesh build_surface_mesh(const QuantizedMesh& mesh) {
    const CornerMesh m = build_corner_mesh(mesh);
    const size_t nv = mesh.positions.size(), nf = mesh.faces.size();
    SurfaceMesh sm;
    sm.reserve(SurfaceMesh::size_type(nv), SurfaceMesh::size_type(m.edges()), SurfaceMesh::size_type(nf));
    for (const GridPoint& p : mesh.positions) sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2]));
    for (uint32_t c : m.edge_corner)
        sm.add_edge(VertexIndex(m.corners[c].vertex), VertexIndex(m.corners[CornerMesh::next(c)].vertex));
    auto halfedge_of = [&](uint32_t c) {
        const HalfedgeIndex h = sm.halfedge(EdgeIndex(m.corners[c].edge));
        return m.edge_corner[m.corners[c].edge] == c ? h : sm.opposite(h);
    };
    for (size_t f = 0; f < nf; ++f) {
        const FaceIndex face = sm.add_face();
        HalfedgeIndex h[3];
        for (uint32_t i = 0; i < 3; ++i) h[i] = halfedge_of(uint32_t(3 * f + i));
        for (int i = 0; i < 3; ++i) {
            sm.set_face(h[i], face);
            sm.set_next(h[i], h[(i + 1) % 3]);
            sm.set_halfedge(sm.target(h[i]), h[i]);
        }
        sm.set_halfedge(face, h[0]);
    }
    // Close the border: each border vertex starts exactly one border halfedge (checked above).
    std::vector<uint32_t> border_from(nv, kNoIndex);
    for (HalfedgeIndex h : sm.halfedges())
        if (sm.is_border(h)) border_from[sm.source(h)] = uint32_t(h);
    for (HalfedgeIndex h : sm.halfedges()) {
        if (!sm.is_border(h)) continue;
        sm.set_next(h, HalfedgeIndex(border_from[sm.target(h)]));
        sm.set_halfedge(sm.target(h), h);  // CGAL: a border vertex's halfedge is a border halfedge
    }
    return sm;
}

QuantizedMesh extract_mesh(const SurfaceMesh& sm, const std::vector<GridPoint>& grid, uint32_t bins) {
    QuantizedMesh out;
    out.bins = bins;
    std::vector<uint32_t> id(sm.num_vertices() + sm.number_of_removed_vertices(), kNoIndex);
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
