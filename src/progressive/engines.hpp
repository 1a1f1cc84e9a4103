// The two simplification engines behind pmtok::simplify. Preconditions as for simplify().
#pragma once

#include "pmtok/progressive.hpp"

namespace pmtok {

ProgressiveMesh simplify_fast(const QuantizedMesh& mesh, SimplifyReport& report);
ProgressiveMesh simplify_cgal(const QuantizedMesh& mesh, SimplifyReport& report);

}  // namespace pmtok
