// Object File Format (ASCII): OFF and its variants with extra per-vertex columns (COFF, NOFF, STOFF,
// 4OFF, nOFF ...). Only the first three coordinates of a vertex are kept; face colours are ignored.
#include <string>
#include <vector>

#include "io/formats.hpp"

namespace pmtok::io {

Mesh read_off(const std::string& path, std::string_view data, ReadReport& report) {
    data = check_text(path, data, "OFF");
    TextCursor c(data, '#');

    // Header keyword: [ST][C][N][4][n]OFF, optionally followed by BINARY.
    c.skip_space();
    size_t dims = 3;
    {
        const char* save = c.pos();
        std::string_view key = c.token();
        if (key.size() >= 3 && key.substr(key.size() - 3) == "OFF") {
            std::string_view prefix = key.substr(0, key.size() - 3);
            bool four = false, n_dim = false;
            for (char ch : prefix) {
                if (ch == '4') {
                    four = true;
                } else if (ch == 'n') {
                    n_dim = true;
                } else if (ch != 'S' && ch != 'T' && ch != 'C' && ch != 'N') {
                    parse_error(path, "not an OFF file (header '" + excerpt(key) + "')");
                }
            }
            if (n_dim) {
                long long d;
                if (!c.read_int(d) || d < 1 || d > 64) parse_error(path, at_line(c.line()) + "bad dimension for nOFF");
                dims = size_t(d);
            }
            if (four) ++dims;
            if (dims < 3) {
                fail(ErrorKind::unsupported, path, "OFF with " + std::to_string(dims) + "-dimensional vertices");
            }
            c.skip_space();
            if (iequals(c.peek_token(), "BINARY")) fail(ErrorKind::unsupported, path, "binary OFF is not supported");
        } else {
            // Some writers omit the keyword; then the file must start with the counts.
            long long probe;
            c.advance(save);
            if (!c.read_int(probe)) parse_error(path, "not an OFF file (no OFF header)");
            c.advance(save);
        }
    }

    long long nv = 0, nf = 0;
    if (!c.read_int(nv) || !c.read_int(nf) || nv < 0 || nf < 0) {
        c.skip_space();
        if (c.eof()) parse_error(path, "missing vertex and face counts (file truncated)");
        parse_error(path, at_line(c.line()) + "bad vertex/face counts");
    }
    c.next_line();  // the edge count, if present, is not needed

    // Each vertex needs at least 2 * dims bytes, each face at least 2 (a bare "0").
    if (uint64_t(nv) > (c.remaining() + 1) / (2 * dims)) {
        parse_error(path, "vertex count " + std::to_string(nv) +
                              " is more than the file can hold (file truncated or header wrong)");
    }
    if (uint64_t(nf) > (c.remaining() + 1) / 2) {
        parse_error(path, "face count " + std::to_string(nf) +
                              " is more than the file can hold (file truncated or header wrong)");
    }

    Mesh mesh;
    mesh.positions.reserve(size_t(nv));
    for (long long i = 0; i < nv; ++i) {
        Vec3 v{0, 0, 0};
        for (size_t k = 0; k < dims; ++k) {
            double d;
            if (!c.read_double(d)) {
                c.skip_space();
                if (c.eof()) {
                    parse_error(path, "vertex " + std::to_string(i) + " of " + std::to_string(nv) +
                                          " missing (file truncated)");
                }
                parse_error(path, at_line(c.line()) + "bad vertex coordinate '" + excerpt(c.peek_token()) + "'");
            }
            if (k < 3) v[k] = d;
        }
        mesh.positions.push_back(v);
        c.next_line();  // colours, normals, texture coordinates
    }

    mesh.faces.reserve(size_t(nf));
    std::vector<uint32_t> corners;
    for (long long i = 0; i < nf; ++i) {
        long long n;
        if (!c.read_int(n)) {
            c.skip_space();
            if (c.eof()) {
                parse_error(path,
                            "face " + std::to_string(i) + " of " + std::to_string(nf) + " missing (file truncated)");
            }
            parse_error(path, at_line(c.line()) + "bad face corner count '" + excerpt(c.peek_token()) + "'");
        }
        const size_t line = c.line();
        if (n < 0 || uint64_t(n) > (c.remaining() + 1) / 2) {
            parse_error(path, at_line(line) + "bad face corner count " + std::to_string(n));
        }
        corners.clear();
        for (long long k = 0; k < n; ++k) {
            long long x;
            if (!c.read_int(x)) {
                c.skip_space();
                if (c.eof()) {
                    parse_error(path, "face " + std::to_string(i) + " of " + std::to_string(nf) +
                                          " incomplete (file truncated)");
                }
                parse_error(path, at_line(c.line()) + "bad vertex index '" + excerpt(c.peek_token()) + "'");
            }
            if (x < 0 || x >= nv) {
                parse_error(path, at_line(c.line()) + "vertex index " + std::to_string(x) + " out of range (" +
                                      std::to_string(nv) + " vertices)");
            }
            corners.push_back(uint32_t(x));
        }
        add_polygon(mesh, corners.data(), corners.size(), report);
        c.next_line();  // face colour
    }
    return mesh;
}

std::string encode_off(const Mesh& mesh) {
    std::string out;
    out.reserve(mesh.positions.size() * 40 + mesh.faces.size() * 24 + 64);
    out += "OFF\n";
    append_uint(out, mesh.positions.size());
    out += ' ';
    append_uint(out, mesh.faces.size());
    out += " 0\n";
    for (const Vec3& v : mesh.positions) append_line(out, "", v);
    for (const Triangle& t : mesh.faces) append_line(out, "3 ", t, 0);
    return out;
}

}  // namespace pmtok::io
