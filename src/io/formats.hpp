// Private to src/io: the per-format readers and writers and what they share (text scanning is in
// text_cursor.hpp, binary access in bytes.hpp).
//
// Every reader gets the whole file in memory (one bulk read) and the path (for messages only), and
// returns a triangle soup. Every writer returns the complete file content as bytes; read_write.cpp
// puts it on disk atomically.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "pmtok/error.hpp"
#include "pmtok/io.hpp"
#include "pmtok/types.hpp"
#include "io/bytes.hpp"
#include "io/text_cursor.hpp"

namespace pmtok::io {

// ---- per-format entry points ---------------------------------------------------------------------

Mesh read_obj(const std::string& path, std::string_view data, ReadReport& report);
Mesh read_ply(const std::string& path, std::string_view data, ReadReport& report);
Mesh read_off(const std::string& path, std::string_view data, ReadReport& report);
Mesh read_stl(const std::string& path, std::string_view data, ReadReport& report);
// binary: the data is a .glb container, otherwise .gltf JSON. External buffers are looked up next
// to path, or refused (unsupported) when in_memory (path is then only a name for messages).
Mesh read_gltf(const std::string& path, std::string_view data, bool binary, bool in_memory, ReadReport& report);

// Writers: the mesh has already been checked (every index < positions.size()).
std::string encode_obj(const Mesh& mesh);
std::string encode_ply(const Mesh& mesh);  // binary little endian, double x y z, uchar/uint lists
std::string encode_off(const Mesh& mesh);
std::string encode_stl(const Mesh& mesh);                         // binary, float32, normals computed
std::string encode_glb(const Mesh& mesh);                         // glTF 2.0 binary, float32 POSITION, uint32 indices
std::string encode_lod_glb(const std::vector<LodLevel>& levels);  // write_lod_glb's bytes

// ---- errors --------------------------------------------------------------------------------------

// Throws Error(kind, "<path>: <what>").
[[noreturn]] void fail(ErrorKind kind, const std::string& path, const std::string& what);
[[noreturn]] inline void parse_error(const std::string& path, const std::string& what) {
    fail(ErrorKind::parse, path, what);
}

// "line 12: " prefix for messages.
inline std::string at_line(size_t line) { return "line " + std::to_string(line) + ": "; }

// A short printable excerpt of a token for messages (non-printable bytes shown as '?').
std::string excerpt(std::string_view token);

// ---- building the soup ---------------------------------------------------------------------------

// Appends a polygon with corners c[0..n) (already validated indices) fan-triangulated around c[0];
// counts polygons with more than 3 corners, and skips (counts) those with fewer than 3.
inline void add_polygon(Mesh& mesh, const uint32_t* c, size_t n, ReadReport& report) {
    if (n < 3) {
        ++report.skipped_elements;
        return;
    }
    if (n > 3) ++report.polygons_triangulated;
    for (size_t i = 1; i + 1 < n; ++i) mesh.faces.push_back({c[0], c[i], c[i + 1]});
}

// Every face index must name a position; throws a parse error naming the first one that does not.
void check_face_indices(const std::string& path, const Mesh& mesh);

// ---- number formatting ---------------------------------------------------------------------------

// Shortest text that reads back as the same double.
inline void append_double(std::string& out, double v) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, size_t(r.ptr - buf));
}
inline void append_uint(std::string& out, uint64_t v) {
    char buf[24];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, size_t(r.ptr - buf));
}
// One text line of a writer: `prefix` then the three values separated by spaces.
inline void append_line(std::string& out, const char* prefix, const Vec3& v) {
    out += prefix;
    for (int i = 0; i < 3; ++i) {
        if (i) out += ' ';
        append_double(out, v[i]);
    }
    out += '\n';
}
inline void append_line(std::string& out, const char* prefix, const Triangle& t, uint64_t base) {
    out += prefix;
    for (int i = 0; i < 3; ++i) {
        if (i) out += ' ';
        append_uint(out, uint64_t(t[i]) + base);
    }
    out += '\n';
}

}  // namespace pmtok::io
