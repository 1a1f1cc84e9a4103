// NumPy arrays to pmtok's plain types and back. Every conversion checks dtype and shape and says
// what it expected, so bad input is a Python exception, never a crash.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "pmtok/prepare.hpp"
#include "pmtok/progressive.hpp"
#include "pmtok/tokens.hpp"
#include "pmtok/types.hpp"

namespace pmtok::python {

namespace py = pybind11;

// (N, 3) real coordinates (any float or integer dtype); raises TypeError / ValueError naming `what`.
std::vector<Vec3> to_positions(const py::handle& array, const char* what = "vertices");
// (M, 3) non-negative integer indices below 2^32.
std::vector<Triangle> to_triangles(const py::handle& array, const char* what = "faces");
// (N, 3) integer grid coordinates in [0, bins).
std::vector<GridPoint> to_grid_points(const py::handle& array, uint32_t bins, const char* what = "grid_vertices");
// A 1-D integer sequence of token ids (any integer dtype, a list, a torch tensor converted by numpy).
std::vector<Token> to_tokens(const py::handle& sequence, const char* what = "tokens");

py::array_t<double> from_positions(const std::vector<Vec3>& positions);
py::array_t<uint16_t> from_grid_points(const std::vector<GridPoint>& points);
py::array_t<int64_t> from_triangles(const std::vector<Triangle>& faces);
py::array_t<uint16_t> from_tokens(const std::vector<Token>& tokens);

// (grid_vertices, faces)
py::tuple mesh_tuple(const QuantizedMesh& mesh);
QuantizedMesh to_quantized_mesh(const py::handle& grid_vertices, const py::handle& faces, uint32_t bins);

// repair=False/None (off), True (the default method, cut), or a method name ("cut", "remove");
// ValueError otherwise.
void set_repair(bool& on, RepairMethod& method, const py::object& repair);

// The vocabulary of `scheme` (a scheme name: "vertexregen", "compact", "compact-v2", "compact-v1") for
// `bins`; InvalidArgumentError otherwise.
Vocabulary vocabulary_for(uint32_t bins, const std::string& scheme);
// The vocabulary to read a finished sequence with (pmtok::vocabulary_of): scheme None takes the one
// token 0 names; a scheme that disagrees with token 0 raises InvalidArgumentError naming both.
Vocabulary vocabulary_of_tokens(const std::vector<Token>& tokens, uint32_t bins, const py::object& scheme);
// `bins` of a call whose bins was positional before 1.0: given in `positional` it still works, with
// a DeprecationWarning; None means 128. TypeError for more positional arguments or bins given twice.
uint32_t bins_argument(const char* call, const py::args& positional, const py::object& bins);

// A report's fields as a dict (counts as int, ratios as float).
py::dict to_dict(const std::vector<Field>& fields);

}  // namespace pmtok::python
