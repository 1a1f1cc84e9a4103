// Preparation::reference (see pmtok/prepare.hpp), behind prepare().
#pragma once

#include "pmtok/prepare.hpp"

namespace pmtok {

// Preconditions as checked by prepare(): bins in range, every face index valid.
Prepared prepare_reference(const Mesh& mesh, const PrepareOptions& options);

}  // namespace pmtok
