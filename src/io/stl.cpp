// STL, ASCII and binary. Every facet becomes three new positions (a soup; merging happens later).
#include <cmath>
#include <string>
#include <vector>

#include "io/formats.hpp"

namespace pmtok::io {

namespace {

constexpr size_t kHeader = 84;  // 80-byte header + uint32 triangle count
constexpr size_t kRecord = 50;  // normal, 3 vertices (float32), uint16 attribute

Mesh read_binary(const std::string& path, std::string_view data) {
    const auto* b = reinterpret_cast<const unsigned char*>(data.data());
    const uint64_t n = load<uint32_t>(b + 80);
    const uint64_t have = (data.size() - kHeader) / kRecord;
    if (n > UINT32_MAX / 3) fail(ErrorKind::unsupported, path, "binary STL with more than 1431655765 triangles");
    if (n > have) {
        parse_error(path, "binary STL header says " + std::to_string(n) + " triangles but the file holds only " +
                              std::to_string(have) + " (truncated, or not an STL file)");
    }
    Mesh mesh;
    mesh.positions.reserve(size_t(n) * 3);
    mesh.faces.reserve(size_t(n));
    const unsigned char* p = b + kHeader;
    for (uint64_t i = 0; i < n; ++i, p += kRecord) {
        const uint32_t base = uint32_t(mesh.positions.size());
        for (int k = 0; k < 3; ++k) {
            const unsigned char* q = p + 12 + 12 * k;
            mesh.positions.push_back({double(load<float>(q)), double(load<float>(q + 4)), double(load<float>(q + 8))});
        }
        mesh.faces.push_back({base, base + 1, base + 2});
    }
    return mesh;
}

Mesh read_ascii(const std::string& path, std::string_view data, ReadReport& report) {
    data = check_text(path, data, "ASCII STL");
    TextCursor c(data);
    Mesh mesh;
    std::vector<uint32_t> corners;
    auto expect = [&](const char* word) {
        std::string_view t = c.token();
        if (!iequals(t, word)) {
            if (t.empty()) parse_error(path, std::string("expected '") + word + "' but the file ends (file truncated)");
            parse_error(path, at_line(c.line()) + "expected '" + word + "', found '" + excerpt(t) + "'");
        }
    };
    expect("solid");
    c.next_line();  // the solid's name
    for (;;) {
        std::string_view t = c.token();
        if (t.empty()) break;  // a missing final endsolid is tolerated
        if (iequals(t, "endsolid") || iequals(t, "solid")) {
            c.next_line();  // name
            continue;
        }
        if (!iequals(t, "facet")) parse_error(path, at_line(c.line()) + "expected 'facet', found '" + excerpt(t) + "'");
        // "normal nx ny nz": ignored up to "outer".
        for (;;) {
            t = c.token();
            if (t.empty()) parse_error(path, "facet incomplete (file truncated)");
            if (iequals(t, "outer")) break;
        }
        expect("loop");
        corners.clear();
        for (;;) {
            t = c.token();
            if (iequals(t, "endloop")) break;
            if (!iequals(t, "vertex")) {
                if (t.empty()) parse_error(path, "facet incomplete (file truncated)");
                parse_error(path, at_line(c.line()) + "expected 'vertex' or 'endloop', found '" + excerpt(t) + "'");
            }
            Vec3 v;
            for (int k = 0; k < 3; ++k) {
                if (!c.read_double(v[k])) {
                    parse_error(path, at_line(c.line()) + "bad vertex coordinate '" + excerpt(c.peek_token()) + "'");
                }
            }
            if (mesh.positions.size() >= UINT32_MAX) parse_error(path, "too many vertices");
            corners.push_back(uint32_t(mesh.positions.size()));
            mesh.positions.push_back(v);
        }
        expect("endfacet");
        add_polygon(mesh, corners.data(), corners.size(), report);
    }
    return mesh;
}

bool starts_with_solid(std::string_view data) {
    size_t i = 0;
    while (i < data.size() && is_space(data[i])) ++i;
    return data.size() - i >= 5 && iequals(data.substr(i, 5), "solid") &&
           (data.size() - i == 5 || is_space(data[i + 5]));
}

}  // namespace

Mesh read_stl(const std::string& path, std::string_view data, ReadReport& report) {
    // Binary when the size matches the triangle count exactly, whatever the header says (binary
    // files whose header starts with "solid" exist). Otherwise ASCII when it starts with "solid" and
    // has no NUL bytes near the start (ASCII never has any, binary floats nearly always do).
    if (data.size() >= kHeader) {
        const uint64_t n = load<uint32_t>(reinterpret_cast<const unsigned char*>(data.data()) + 80);
        if (kHeader + kRecord * n == data.size()) return read_binary(path, data);
    }
    const size_t probe = data.size() < 512 ? data.size() : 512;
    const bool has_nul = std::memchr(data.data(), 0, probe) != nullptr;
    if (starts_with_solid(data) && !has_nul) {
        const ReadReport before = report;
        try {
            return read_ascii(path, data, report);
        } catch (const Error&) {
            report = before;
            // A binary file whose header starts with "solid", has no NUL byte early on and carries
            // trailing bytes: read it as binary if it can be, else report the ASCII error.
            if (data.size() < kHeader) throw;
            const uint64_t n = load<uint32_t>(reinterpret_cast<const unsigned char*>(data.data()) + 80);
            if (n == 0 || kHeader + kRecord * n > data.size()) throw;
        }
    }
    if (data.size() < kHeader) parse_error(path, "too short for a binary STL file and not ASCII STL");
    return read_binary(path, data);  // trailing bytes after the triangles are tolerated
}

std::string encode_stl(const Mesh& mesh) {
    std::string out;
    out.reserve(kHeader + kRecord * mesh.faces.size());
    std::string header = "binary STL written by pmtok";
    header.resize(80, '\0');
    out += header;
    append_le(out, uint32_t(mesh.faces.size()));
    for (const Triangle& t : mesh.faces) {
        const Vec3& a = mesh.positions[t[0]];
        const Vec3& b = mesh.positions[t[1]];
        const Vec3& c = mesh.positions[t[2]];
        const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
        const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
        const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        for (double& x : n) x = (len > 0 && std::isfinite(len)) ? x / len : 0.0;
        for (double x : n) append_le(out, float(x));
        for (const Vec3* p : {&a, &b, &c})
            for (double x : *p) append_le(out, float(x));
        append_le(out, uint16_t(0));
    }
    return out;
}

}  // namespace pmtok::io
