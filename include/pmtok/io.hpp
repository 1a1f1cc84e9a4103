// Reading and writing meshes: OBJ, PLY, OFF, STL, glTF 2.0 (.gltf/.glb).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pmtok/types.hpp"

namespace pmtok {

enum class MeshFormat { unknown, obj, ply, off, stl, gltf, glb };

// The format a path names by its extension (case-insensitive); unknown when it names none.
MeshFormat format_from_path(const std::string& path);
// The format a name gives ("obj", "glb", ... or with a leading dot, case-insensitive); unknown otherwise.
MeshFormat format_from_name(const std::string& name);
const char* to_string(MeshFormat format);
// What read_mesh reads (every format but unknown) and what write_mesh writes (also not gltf: write glb).
bool is_readable(MeshFormat format);
bool is_writable(MeshFormat format);
// The extensions, for messages and --help: ".obj .ply .off .stl .gltf .glb" and ".obj .ply .off .stl .glb".
std::string readable_extensions();
std::string writable_extensions();
// Whether read_mesh reads the file `path` names by its extension (how directories are searched).
inline bool is_mesh_path(const std::string& path) { return is_readable(format_from_path(path)); }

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

// Reads a mesh from bytes already in memory (an archive member, an object-store blob), as read_mesh
// would read a file of that format; `name` stands for the path in error messages. A .gltf whose
// buffers are separate files cannot be read this way (Error(unsupported)); embedded data: URIs and GLB
// buffers are read. Throws Error(unsupported) for MeshFormat::unknown.
Mesh read_mesh_from_memory(std::string_view bytes, MeshFormat format, const std::string& name = "<memory>",
                           ReadReport* report = nullptr);

// ---- many inputs ----------------------------------------------------------------------------------
// One input of a multi-mesh job. `error` is set when the argument itself is broken (an unreadable
// @list file or directory); a missing mesh file is left to the reader, which names the problem.
struct InputPath {
    std::string path;
    std::string error;
};

// Expands arguments in order, as every pmtok command that takes many meshes does: a directory becomes
// its mesh files (is_mesh_path; recursively, sorted by path), "@FILE" the paths listed in FILE (one per
// line; surrounding blanks trimmed; empty lines and lines starting with '#' skipped; each expanded like
// an argument, but not as a further @list), anything else is taken as a mesh path. Never throws.
std::vector<InputPath> expand_inputs(const std::vector<std::string>& args);

// FNV-1a 64 of a file's bytes: pmtok dataset's content hash and augmentation key. Throws Error(io).
uint64_t content_hash(const std::string& path);

// Writes a mesh; the format follows the extension (.obj .ply .off .stl .glb). PLY and STL are written
// binary little-endian. The file appears only when complete (written to a temporary name, renamed).
// Throws pmtok::Error (kind io) on failure, or invalid_argument for an unknown extension (or .gltf:
// write .glb), a face index outside the positions, or more than 2^32 - 1 positions.
void write_mesh(const std::string& path, const Mesh& mesh);

// One level of detail for write_lod_glb: its mesh and the glTF node's name.
struct LodLevel {
    std::string name;
    Mesh mesh;
};

// Writes levels of detail, given from coarse to fine, as one .glb (docs/format.md, "One GLB with every
// level"): node 0 holds the finest level and is the scene's only node; it names the coarser levels'
// nodes, finest first, in the MSFT_lod extension, with switching hints in extras.MSFT_screencoverage.
// Atomic and throwing like write_mesh (the checks apply to every level).
void write_lod_glb(const std::string& path, const std::vector<LodLevel>& levels);

}  // namespace pmtok
