// Reading and writing meshes: OBJ, PLY, OFF, STL, glTF 2.0 (.gltf/.glb).
#pragma once

#include <cstddef>
#include <string>

#include "pmtok/types.hpp"

namespace pmtok {

enum class MeshFormat { unknown, obj, ply, off, stl, gltf, glb };

// The format a path names by its extension (case-insensitive); unknown when it names none.
MeshFormat format_from_path(const std::string& path);
const char* to_string(MeshFormat format);

// What reading a file noticed besides the geometry.
struct ReadReport {
    MeshFormat format = MeshFormat::unknown;
    size_t polygons_triangulated = 0;  // faces with more than 3 corners, fan-triangulated
    size_t skipped_primitives = 0;     // glTF primitives of a mode other than triangles/strip/fan
    size_t skipped_elements = 0;       // faces with fewer than 3 corners, points, lines
};

// Reads a triangle soup. Faces reference positions as stored (no merging happens here).
// Throws pmtok::Error (kind io, parse or unsupported) whose message starts with the path and names
// the problem. Never allocates more than the file can actually contain; for glTF, whose instancing
// multiplies geometry and whose accessors without a buffer view (all zeros) cost no bytes, the mesh
// read may take up to 64 times the input's bytes plus 64 MiB (else Error(parse)). A glTF file's
// external buffers are read from its directory and below only (else Error(unsupported)); images are
// never read.
Mesh read_mesh(const std::string& path, ReadReport* report = nullptr);

// Writes a mesh; the format follows the extension (.obj .ply .off .stl .glb). PLY and STL are written
// binary little-endian. The file appears only when complete (written to a temporary name, renamed).
// Throws pmtok::Error (kind io) on failure, or invalid_argument for an unknown extension (or .gltf:
// write .glb), a face index outside the positions, or more than 2^32 - 1 positions.
void write_mesh(const std::string& path, const Mesh& mesh);

}  // namespace pmtok
