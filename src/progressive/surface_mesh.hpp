// The CGAL Surface_mesh the cgal engine works on, and conversions to and from it.
#pragma once

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

#include "pmtok/types.hpp"

namespace pmtok {

using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using VertexIndex = SurfaceMesh::Vertex_index;
using HalfedgeIndex = SurfaceMesh::Halfedge_index;
using EdgeIndex = SurfaceMesh::Edge_index;
using FaceIndex = SurfaceMesh::Face_index;

// Vertex i of the result is positions[i] (as a double point on the grid). Throws
// pmtok::Error(invalid_argument) when the faces are not an oriented manifold.
SurfaceMesh build_surface_mesh(const QuantizedMesh& mesh);

// The live vertices and faces of `sm`, compacted. `grid` maps each vertex index to its grid point.
QuantizedMesh extract_mesh(const SurfaceMesh& sm, const std::vector<GridPoint>& grid, uint32_t bins);

}  // namespace pmtok
