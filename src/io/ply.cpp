// Stanford PLY: ascii, binary_little_endian and binary_big_endian. Reads the vertex positions and the
// face (or tristrips) vertex index lists; every other element and property is skipped.
#include <cmath>
#include <string>
#include <vector>

#include "io/formats.hpp"

namespace pmtok::io {

namespace {

enum class PlyType : uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };

size_t type_size(PlyType t) {
    switch (t) {
        case PlyType::i8:
        case PlyType::u8: return 1;
        case PlyType::i16:
        case PlyType::u16: return 2;
        case PlyType::i32:
        case PlyType::u32:
        case PlyType::f32: return 4;
        case PlyType::f64: return 8;
    }
    return 1;
}

bool is_integral(PlyType t) { return t != PlyType::f32 && t != PlyType::f64; }

bool parse_type(std::string_view s, PlyType& t) {
    static const struct {
        const char* name;
        PlyType type;
    } names[] = {
        {"char", PlyType::i8},   {"int8", PlyType::i8},     {"uchar", PlyType::u8},   {"uint8", PlyType::u8},
        {"short", PlyType::i16}, {"int16", PlyType::i16},   {"ushort", PlyType::u16}, {"uint16", PlyType::u16},
        {"int", PlyType::i32},   {"int32", PlyType::i32},   {"uint", PlyType::u32},   {"uint32", PlyType::u32},
        {"float", PlyType::f32}, {"float32", PlyType::f32}, {"double", PlyType::f64}, {"float64", PlyType::f64}};
    for (const auto& n : names) {
        if (s == n.name) {
            t = n.type;
            return true;
        }
    }
    return false;
}

struct Property {
    std::string name;
    bool is_list = false;
    PlyType type = PlyType::f32;       // value type (list items for lists)
    PlyType count_type = PlyType::u8;  // lists only
};

struct Element {
    std::string name;
    uint64_t count = 0;
    std::vector<Property> props;
    size_t header_line = 0;
};

enum class Encoding { ascii, binary_le, binary_be };

// What to take from an element.
enum class Role { skip, vertex, face, tristrips };

struct Plan {
    Role role = Role::skip;
    int x = -1, y = -1, z = -1;  // vertex: property indices
    int list = -1;               // face/tristrips: the vertex index list property
};

double to_double(const unsigned char* p, PlyType t, bool big) {
    switch (t) {
        case PlyType::i8: return double(static_cast<int8_t>(*p));
        case PlyType::u8: return double(*p);
        case PlyType::i16: return double(load<int16_t>(p, big));
        case PlyType::u16: return double(load<uint16_t>(p, big));
        case PlyType::i32: return double(load<int32_t>(p, big));
        case PlyType::u32: return double(load<uint32_t>(p, big));
        case PlyType::f32: return double(load<float>(p, big));
        case PlyType::f64: return load<double>(p, big);
    }
    return 0;
}

// Integral types only.
long long to_int(const unsigned char* p, PlyType t, bool big) {
    switch (t) {
        case PlyType::i8: return static_cast<int8_t>(*p);
        case PlyType::u8: return *p;
        case PlyType::i16: return load<int16_t>(p, big);
        case PlyType::u16: return load<uint16_t>(p, big);
        case PlyType::i32: return load<int32_t>(p, big);
        case PlyType::u32: return load<uint32_t>(p, big);
        default: return 0;
    }
}

// Vertex indices stored as floating point (seen in the wild): accepted when integral.
bool float_index(double d, long long& out) {
    if (!(d >= -1 && d <= 4294967295.0) || d != std::floor(d)) return false;
    out = static_cast<long long>(d);
    return true;
}

class PlyReader {
public:
    PlyReader(const std::string& path, std::string_view data, ReadReport& report)
        : path_(path), data_(data), report_(report) {}

    Mesh read() {
        size_t body = parse_header();
        std::vector<Plan> plans = make_plans();
        if (encoding_ == Encoding::ascii) {
            read_ascii(body, plans);
        } else {
            read_binary(body, plans);
        }
        check_face_indices(path_, mesh_);
        return std::move(mesh_);
    }

private:
    [[noreturn]] void header_error(size_t line, const std::string& what) {
        parse_error(path_, "header " + at_line(line) + what);
    }

    // Returns the offset of the body (just after the end_header line).
    size_t parse_header() {
        if (data_.size() < 3 || data_.substr(0, 3) != "ply") parse_error(path_, "not a PLY file (no 'ply' magic)");
        size_t pos = 0;
        size_t line = 0;
        bool have_format = false;
        for (;;) {
            if (pos >= data_.size()) parse_error(path_, "header has no end_header line (file truncated?)");
            size_t nl = data_.find('\n', pos);
            size_t next = nl == std::string_view::npos ? data_.size() : nl + 1;
            std::string_view text = data_.substr(pos, (nl == std::string_view::npos ? data_.size() : nl) - pos);
            ++line;
            pos = next;
            // Split into words.
            std::vector<std::string_view> w;
            {
                size_t i = 0;
                while (i < text.size()) {
                    while (i < text.size() && is_space(text[i])) ++i;
                    size_t s = i;
                    while (i < text.size() && !is_space(text[i])) ++i;
                    if (i > s) w.push_back(text.substr(s, i - s));
                }
            }
            if (line == 1) {
                if (w.size() != 1 || w[0] != "ply") parse_error(path_, "not a PLY file (first line is not 'ply')");
                continue;
            }
            if (w.empty()) continue;
            const std::string_view key = w[0];
            if (key == "comment" || key == "obj_info") continue;
            if (key == "end_header") {
                if (!have_format) header_error(line, "no format line");
                if (nl == std::string_view::npos) return data_.size();
                // The body starts after "end_header\n"; tolerate "end_header\r\n" (then \r is before \n).
                return next;
            }
            if (key == "format") {
                if (w.size() < 2) header_error(line, "bad format line");
                if (w[1] == "ascii") {
                    encoding_ = Encoding::ascii;
                } else if (w[1] == "binary_little_endian") {
                    encoding_ = Encoding::binary_le;
                } else if (w[1] == "binary_big_endian") {
                    encoding_ = Encoding::binary_be;
                } else {
                    header_error(line, "unknown format '" + excerpt(w[1]) + "'");
                }
                have_format = true;
            } else if (key == "element") {
                if (w.size() < 3) header_error(line, "bad element line");
                Element e;
                e.name = std::string(w[1]);
                long long count = 0;
                const char* q = parse_int(w[2].data(), w[2].data() + w[2].size(), count);
                if (q != w[2].data() + w[2].size() || count < 0) {
                    header_error(line, "bad element count '" + excerpt(w[2]) + "'");
                }
                e.count = uint64_t(count);
                e.header_line = line;
                elements_.push_back(std::move(e));
            } else if (key == "property") {
                if (elements_.empty()) header_error(line, "property before any element");
                Property p;
                if (w.size() >= 2 && w[1] == "list") {
                    if (w.size() < 5) header_error(line, "bad list property line");
                    p.is_list = true;
                    if (!parse_type(w[2], p.count_type)) header_error(line, "unknown type '" + excerpt(w[2]) + "'");
                    if (!parse_type(w[3], p.type)) header_error(line, "unknown type '" + excerpt(w[3]) + "'");
                    if (!is_integral(p.count_type)) header_error(line, "list count type must be an integer type");
                    p.name = std::string(w[4]);
                } else {
                    if (w.size() < 3) header_error(line, "bad property line");
                    if (!parse_type(w[1], p.type)) header_error(line, "unknown type '" + excerpt(w[1]) + "'");
                    p.name = std::string(w[2]);
                }
                elements_.back().props.push_back(std::move(p));
            }
            // Any other line is ignored: some writers put free text in the header without "comment".
        }
    }

    std::vector<Plan> make_plans() {
        std::vector<Plan> plans(elements_.size());
        bool have_vertex = false;
        for (size_t i = 0; i < elements_.size(); ++i) {
            const Element& e = elements_[i];
            Plan& p = plans[i];
            if (e.name == "vertex" && !have_vertex) {
                have_vertex = true;
                for (size_t k = 0; k < e.props.size(); ++k) {
                    const Property& pr = e.props[k];
                    if (pr.is_list) continue;
                    if (pr.name == "x" && p.x < 0) p.x = int(k);
                    if (pr.name == "y" && p.y < 0) p.y = int(k);
                    if (pr.name == "z" && p.z < 0) p.z = int(k);
                }
                if (p.x < 0 || p.y < 0 || p.z < 0) {
                    header_error(e.header_line, "element vertex lacks an x, y or z property");
                }
                if (e.count > UINT32_MAX) header_error(e.header_line, "too many vertices");
                p.role = Role::vertex;
            } else if (e.name == "face" || e.name == "tristrips") {
                for (size_t k = 0; k < e.props.size(); ++k) {
                    const Property& pr = e.props[k];
                    if (pr.is_list && (pr.name == "vertex_indices" || pr.name == "vertex_index")) {
                        p.list = int(k);
                        break;
                    }
                }
                if (p.list < 0) {
                    if (e.count > 0) {
                        fail(ErrorKind::unsupported, path_,
                             "element " + e.name + " has no vertex_indices list property");
                    }
                    continue;
                }
                p.role = e.name == "face" ? Role::face : Role::tristrips;
            }
        }
        return plans;
    }

    [[noreturn]] void truncated(const Element& e, uint64_t i) {
        parse_error(path_,
                    e.name + " " + std::to_string(i) + " of " + std::to_string(e.count) + " missing (file truncated)");
    }
    [[noreturn]] void too_many(const Element& e) {
        parse_error(path_, "element " + e.name + " count " + std::to_string(e.count) +
                               " is more than the rest of the file can hold (file truncated or header wrong)");
    }

    // Adds one face / strip from raw indices.
    void add_indices(const Element& e, uint64_t i, Role role, const long long* idx, size_t n) {
        corners_.clear();
        if (role == Role::face) {
            for (size_t k = 0; k < n; ++k) {
                if (idx[k] < 0 || idx[k] > (long long)UINT32_MAX) bad_index(e, i, idx[k]);
                corners_.push_back(uint32_t(idx[k]));
            }
            add_polygon(mesh_, corners_.data(), corners_.size(), report_);
            return;
        }
        // Triangle strips, restarted by -1; odd triangles have their winding flipped.
        size_t run = 0;
        for (size_t k = 0; k <= n; ++k) {
            if (k == n || idx[k] == -1) {
                if (run > 0 && run < 3) ++report_.skipped_elements;
                for (size_t t = 0; t + 2 < run; ++t) {
                    uint32_t a = corners_[t], b = corners_[t + 1], c = corners_[t + 2];
                    if (t % 2 == 0) {
                        mesh_.faces.push_back({a, b, c});
                    } else {
                        mesh_.faces.push_back({b, a, c});
                    }
                }
                corners_.clear();
                run = 0;
                continue;
            }
            if (idx[k] < 0 || idx[k] > (long long)UINT32_MAX) bad_index(e, i, idx[k]);
            corners_.push_back(uint32_t(idx[k]));
            ++run;
        }
    }
    [[noreturn]] void bad_index(const Element& e, uint64_t i, long long v) {
        parse_error(path_, e.name + " " + std::to_string(i) + ": bad vertex index " + std::to_string(v));
    }

    // ---- ascii ---------------------------------------------------------------------------------

    void read_ascii(size_t body, const std::vector<Plan>& plans) {
        TextCursor c(data_.substr(body));
        const size_t base_line = header_lines(body);
        auto where = [&](const TextCursor& cur) { return "line " + std::to_string(base_line + cur.line() - 1) + ": "; };
        std::vector<long long> idx;
        for (size_t ei = 0; ei < elements_.size(); ++ei) {
            const Element& e = elements_[ei];
            const Plan& plan = plans[ei];
            if (e.props.empty() || e.count == 0) continue;
            // Each value takes at least one character and one separator (the very last needs none).
            if (e.count > (c.remaining() + 1) / (2 * e.props.size())) too_many(e);
            if (plan.role == Role::vertex) mesh_.positions.reserve(size_t(e.count));
            if (plan.role == Role::face) mesh_.faces.reserve(size_t(e.count));
            for (uint64_t i = 0; i < e.count; ++i) {
                Vec3 v{0, 0, 0};
                for (size_t k = 0; k < e.props.size(); ++k) {
                    const Property& pr = e.props[k];
                    if (!pr.is_list) {
                        if (plan.role == Role::vertex && (int(k) == plan.x || int(k) == plan.y || int(k) == plan.z)) {
                            double d;
                            if (!c.read_double(d)) {
                                c.skip_space();
                                if (c.eof()) truncated(e, i);
                                parse_error(path_, where(c) + e.name + " " + std::to_string(i) + ": bad value '" +
                                                       excerpt(c.peek_token()) + "' for " + pr.name);
                            }
                            v[int(k) == plan.x ? 0 : int(k) == plan.y ? 1 : 2] = d;
                        } else {
                            if (c.token().empty()) truncated(e, i);
                        }
                        continue;
                    }
                    long long n;
                    if (!c.read_int(n)) {
                        c.skip_space();
                        if (c.eof()) truncated(e, i);
                        parse_error(path_, where(c) + e.name + " " + std::to_string(i) + ": bad list count '" +
                                               excerpt(c.peek_token()) + "' for " + pr.name);
                    }
                    if (n < 0) {
                        parse_error(path_, where(c) + e.name + " " + std::to_string(i) + ": negative list count");
                    }
                    if (uint64_t(n) > (c.remaining() + 1) / 2) truncated(e, i);
                    const bool wanted = int(k) == plan.list;
                    if (wanted) idx.resize(size_t(n));
                    for (long long j = 0; j < n; ++j) {
                        if (wanted) {
                            long long x = 0;
                            bool good;
                            if (is_integral(pr.type)) {
                                good = c.read_int(x);
                            } else {
                                double d;
                                good = c.read_double(d) && float_index(d, x);
                            }
                            if (!good) {
                                c.skip_space();
                                if (c.eof()) truncated(e, i);
                                parse_error(path_, where(c) + e.name + " " + std::to_string(i) +
                                                       ": bad vertex index '" + excerpt(c.peek_token()) + "'");
                            }
                            idx[size_t(j)] = x;
                        } else if (c.token().empty()) {
                            truncated(e, i);
                        }
                    }
                    if (wanted) add_indices(e, i, plan.role, idx.data(), idx.size());
                }
                if (plan.role == Role::vertex) mesh_.positions.push_back(v);
            }
        }
    }

    size_t header_lines(size_t body) const {
        size_t n = 1;
        for (size_t i = 0; i < body; ++i) n += data_[i] == '\n';
        return n;
    }

    // ---- binary --------------------------------------------------------------------------------

    void read_binary(size_t body, const std::vector<Plan>& plans) {
        const bool big = encoding_ == Encoding::binary_be;
        const auto* begin = reinterpret_cast<const unsigned char*>(data_.data());
        ByteReader r(begin + body, begin + data_.size(), big);
        std::vector<long long> idx;
        for (size_t ei = 0; ei < elements_.size(); ++ei) {
            const Element& e = elements_[ei];
            const Plan& plan = plans[ei];
            if (e.props.empty() || e.count == 0) continue;
            size_t min_size = 0;
            bool fixed = true;
            for (const Property& p : e.props) {
                min_size += p.is_list ? type_size(p.count_type) : type_size(p.type);
                fixed = fixed && !p.is_list;
            }
            if (e.count > r.remaining() / min_size) {
                if (fixed) truncated(e, r.remaining() / min_size);
                too_many(e);
            }
            if (fixed) {
                // Every instance has the same size: read at computed offsets.
                const size_t stride = min_size;
                if (plan.role == Role::vertex) {
                    size_t off[3] = {0, 0, 0};
                    PlyType type[3] = {PlyType::f32, PlyType::f32, PlyType::f32};
                    size_t o = 0;
                    for (size_t k = 0; k < e.props.size(); ++k) {
                        for (int a = 0; a < 3; ++a) {
                            if (int(k) == (a == 0 ? plan.x : a == 1 ? plan.y : plan.z)) {
                                off[a] = o;
                                type[a] = e.props[k].type;
                            }
                        }
                        o += type_size(e.props[k].type);
                    }
                    mesh_.positions.reserve(size_t(e.count));
                    const unsigned char* p = r.pos();
                    for (uint64_t i = 0; i < e.count; ++i, p += stride) {
                        mesh_.positions.push_back({to_double(p + off[0], type[0], big),
                                                   to_double(p + off[1], type[1], big),
                                                   to_double(p + off[2], type[2], big)});
                    }
                }
                r.skip_unchecked(size_t(e.count) * stride);
                continue;
            }
            if (plan.role == Role::face) mesh_.faces.reserve(size_t(e.count));
            if (plan.role == Role::vertex) mesh_.positions.reserve(size_t(e.count));
            for (uint64_t i = 0; i < e.count; ++i) {
                Vec3 v{0, 0, 0};
                for (size_t k = 0; k < e.props.size(); ++k) {
                    const Property& pr = e.props[k];
                    if (!pr.is_list) {
                        const size_t sz = type_size(pr.type);
                        if (!r.has(sz)) truncated(e, i);
                        if (plan.role == Role::vertex) {
                            if (int(k) == plan.x) v[0] = to_double(r.pos(), pr.type, big);
                            if (int(k) == plan.y) v[1] = to_double(r.pos(), pr.type, big);
                            if (int(k) == plan.z) v[2] = to_double(r.pos(), pr.type, big);
                        }
                        r.skip_unchecked(sz);
                        continue;
                    }
                    const size_t csz = type_size(pr.count_type);
                    if (!r.has(csz)) truncated(e, i);
                    const long long n = to_int(r.pos(), pr.count_type, big);
                    r.skip_unchecked(csz);
                    if (n < 0) parse_error(path_, e.name + " " + std::to_string(i) + ": negative list count");
                    const size_t isz = type_size(pr.type);
                    if (uint64_t(n) > r.remaining() / isz) truncated(e, i);
                    if (int(k) == plan.list) {
                        idx.resize(size_t(n));
                        for (long long j = 0; j < n; ++j) {
                            const unsigned char* q = r.pos() + size_t(j) * isz;
                            if (is_integral(pr.type)) {
                                idx[size_t(j)] = to_int(q, pr.type, big);
                            } else if (!float_index(to_double(q, pr.type, big), idx[size_t(j)])) {
                                parse_error(path_, e.name + " " + std::to_string(i) + ": vertex index " +
                                                       std::to_string(to_double(q, pr.type, big)) +
                                                       " is not an integer");
                            }
                        }
                        add_indices(e, i, plan.role, idx.data(), idx.size());
                    }
                    r.skip_unchecked(size_t(n) * isz);
                }
                if (plan.role == Role::vertex) mesh_.positions.push_back(v);
            }
        }
    }

    const std::string& path_;
    std::string_view data_;
    ReadReport& report_;
    Encoding encoding_ = Encoding::ascii;
    std::vector<Element> elements_;
    Mesh mesh_;
    std::vector<uint32_t> corners_;
};

}  // namespace

Mesh read_ply(const std::string& path, std::string_view data, ReadReport& report) {
    return PlyReader(path, data, report).read();
}

std::string encode_ply(const Mesh& mesh) {
    std::string out;
    out += "ply\nformat binary_little_endian 1.0\ncomment pmtok\nelement vertex ";
    append_uint(out, mesh.positions.size());
    out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
    append_uint(out, mesh.faces.size());
    out += "\nproperty list uchar uint vertex_indices\nend_header\n";
    out.reserve(out.size() + mesh.positions.size() * 24 + mesh.faces.size() * 13);
    for (const Vec3& v : mesh.positions) {
        append_le(out, v[0]);
        append_le(out, v[1]);
        append_le(out, v[2]);
    }
    for (const Triangle& t : mesh.faces) {
        out += char(3);
        append_le(out, t[0]);
        append_le(out, t[1]);
        append_le(out, t[2]);
    }
    return out;
}

}  // namespace pmtok::io
