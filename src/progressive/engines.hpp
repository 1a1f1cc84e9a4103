// The simplification engines behind pmtok::simplify. Preconditions as for simplify().
#pragma once

#include "pmtok/progressive.hpp"

namespace pmtok {

ProgressiveMesh simplify_fast(const QuantizedMesh& mesh, SimplifyReport& report);
ProgressiveMesh simplify_cgal(const QuantizedMesh& mesh, SimplifyReport& report);
// Expects `mesh` as prepare() with Preparation::reference leaves it (the order of its vertices and
// faces is the order the reference's Surface_mesh is built in).
ProgressiveMesh simplify_reference(const QuantizedMesh& mesh, SimplifyReport& report);

}  // namespace pmtok
