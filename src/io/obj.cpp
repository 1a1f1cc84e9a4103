// Wavefront OBJ: reads `v` and `f` lines, writes `v` and `f` lines.
#include <string>
#include <vector>

#include "io/formats.hpp"

namespace pmtok::io {

namespace {

// A keyword of one letter followed by a blank or a line end ("v 1 2 3", "f 1 2 3", "l 1 2").
bool is_keyword(const TextCursor& c, char k) {
    const char* p = c.pos();
    if (*p != k) return false;
    const char* q = p + 1;
    return q == c.end() || is_space(*q) || (*q == '\\');
}

// Counts the lines that start with "v " and "f " (a quick pass that lets the vectors be sized
// once; polygons add a few more faces).
void estimate_counts(std::string_view data, size_t& vertices, size_t& faces) {
    vertices = faces = 0;
    const char* p = data.data();
    const char* end = p + data.size();
    while (p < end) {
        while (p < end && is_blank(*p)) ++p;
        if (end - p >= 2 && is_blank(p[1])) {
            vertices += *p == 'v';
            faces += *p == 'f';
        }
        const void* nl = std::memchr(p, '\n', size_t(end - p));
        if (nl == nullptr) break;
        p = static_cast<const char*>(nl) + 1;
    }
}

}  // namespace

Mesh read_obj(const std::string& path, std::string_view data, ReadReport& report) {
    data = check_text(path, data, "OBJ");
    TextCursor c(data, '#', /*continuation=*/true);
    Mesh mesh;
    {
        size_t nv, nf;
        estimate_counts(data, nv, nf);
        mesh.positions.reserve(nv);
        mesh.faces.reserve(nf);
    }
    std::vector<uint32_t> corners;
    // Positive indices may refer to vertices defined later in the file; they are checked at the end
    // against the largest one seen (and the line it was on).
    long long max_index = 0;
    size_t max_index_line = 0;

    while (!c.eof()) {
        c.skip_blanks();
        if (c.at_line_end()) {
            c.next_line();
            continue;
        }
        const size_t line = c.line();
        if (is_keyword(c, 'v')) {
            c.advance(c.pos() + 1);
            Vec3 v;
            for (int k = 0; k < 3; ++k) {
                if (!c.read_double_inline(v[k])) {
                    c.skip_blanks();
                    if (c.at_line_end()) {
                        parse_error(path, at_line(line) + "vertex with fewer than 3 coordinates");
                    }
                    parse_error(path, at_line(line) + "bad vertex coordinate '" + excerpt(c.peek_token()) + "'");
                }
            }
            if (mesh.positions.size() >= UINT32_MAX) parse_error(path, at_line(line) + "too many vertices");
            mesh.positions.push_back(v);
            c.next_line();  // w, vertex colours, ...
        } else if (is_keyword(c, 'f')) {
            c.advance(c.pos() + 1);
            corners.clear();
            for (;;) {
                c.skip_blanks();
                if (c.at_line_end()) break;
                long long i = 0;
                const char* q = parse_int(c.pos(), c.end(), i);
                if (q == nullptr) {
                    parse_error(path, at_line(line) + "bad face corner '" + excerpt(c.peek_token()) + "'");
                }
                if (q != c.end() && *q == '/') {
                    // i/j, i//k, i/j/k: texture and normal indices are not needed.
                    while (q != c.end() && !c.at_delimiter(q)) ++q;
                } else if (!c.at_delimiter(q)) {
                    parse_error(path, at_line(line) + "bad face corner '" + excerpt(c.peek_token()) + "'");
                }
                c.advance(q);
                long long index;
                if (i > 0) {
                    if (i > max_index) {
                        max_index = i;
                        max_index_line = line;
                    }
                    if (i > (long long)UINT32_MAX) {
                        parse_error(path, at_line(line) + "vertex index " + std::to_string(i) + " out of range");
                    }
                    index = i - 1;
                } else if (i < 0) {
                    index = (long long)mesh.positions.size() + i;
                    if (index < 0) {
                        parse_error(path, at_line(line) + "relative vertex index " + std::to_string(i) +
                                              " out of range (" + std::to_string(mesh.positions.size()) +
                                              " vertices so far)");
                    }
                } else {
                    parse_error(path, at_line(line) + "vertex index 0 (OBJ indices start at 1)");
                }
                corners.push_back(uint32_t(index));
            }
            add_polygon(mesh, corners.data(), corners.size(), report);
            c.next_line();
        } else if (is_keyword(c, 'l') || is_keyword(c, 'p')) {
            ++report.skipped_elements;  // lines and points
            c.next_line();
        } else {
            c.next_line();  // vt, vn, g, o, usemtl, mtllib, s, comments, unknown statements
        }
    }
    if (max_index > (long long)mesh.positions.size()) {
        parse_error(path, at_line(max_index_line) + "vertex index " + std::to_string(max_index) +
                              " out of range (the file has " + std::to_string(mesh.positions.size()) + " vertices)");
    }
    return mesh;
}

std::string encode_obj(const Mesh& mesh) {
    std::string out;
    out.reserve(mesh.positions.size() * 40 + mesh.faces.size() * 24 + 64);
    out += "# pmtok\n";
    for (const Vec3& v : mesh.positions) append_line(out, "v ", v);
    for (const Triangle& t : mesh.faces) append_line(out, "f ", t, 1);  // OBJ counts from 1
    return out;
}

}  // namespace pmtok::io
