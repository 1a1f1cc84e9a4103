#include "progressive/surface_mesh.hpp"

#include "pmtok/error.hpp"

namespace pmtok {

SurfaceMesh build_surface_mesh(const QuantizedMesh& mesh) {
    SurfaceMesh sm;
    sm.reserve(SurfaceMesh::size_type(mesh.positions.size()), SurfaceMesh::size_type(mesh.faces.size() * 3 / 2 + 3),
               SurfaceMesh::size_type(mesh.faces.size()));
    for (const GridPoint& p : mesh.positions) sm.add_vertex(Kernel::Point_3(p[0], p[1], p[2]));
    for (const Triangle& f : mesh.faces) {
        const FaceIndex fi = sm.add_face(VertexIndex(f[0]), VertexIndex(f[1]), VertexIndex(f[2]));
        if (fi == SurfaceMesh::null_face())
            throw Error(ErrorKind::invalid_argument, "mesh is not an oriented manifold (a face cannot be added)");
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
