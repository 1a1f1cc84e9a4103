// Private to src/io: the per-format readers and writers, and the small parsing helpers they share.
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
std::string encode_stl(const Mesh& mesh);  // binary, float32, normals computed
std::string encode_glb(const Mesh& mesh);  // glTF 2.0 binary, float32 POSITION, uint32 indices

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

// ---- number parsing (no locale, no allocation) ---------------------------------------------------

// Parses a decimal floating-point number at [p, end) (optional leading '+' or '-', "inf"/"nan"
// accepted). Returns the end of the number or nullptr when there is none. Values that overflow give
// +-inf, values that underflow give +-0 (like strtod).
const char* parse_double_slow(const char* p, const char* end, double& out);
inline const char* parse_double(const char* p, const char* end, double& out) {
    const char* s = p;
    if (s != end && *s == '+') {
        ++s;
        if (s != end && (*s == '+' || *s == '-')) return nullptr;
    }
    auto r = std::from_chars(s, end, out, std::chars_format::general);
    if (r.ec == std::errc()) return r.ptr;
    if (r.ec == std::errc::result_out_of_range) return parse_double_slow(p, r.ptr, out);
    return nullptr;
}

// Parses a decimal integer (optional sign). nullptr when there is none or it does not fit.
inline const char* parse_int(const char* p, const char* end, long long& out) {
    const char* s = p;
    if (s != end && *s == '+') {
        ++s;
        if (s != end && (*s == '+' || *s == '-')) return nullptr;
    }
    auto r = std::from_chars(s, end, out, 10);
    if (r.ec != std::errc()) return nullptr;
    return r.ptr;
}

// ---- text scanning -------------------------------------------------------------------------------

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
inline bool is_newline(char c) { return c == '\n' || c == '\r'; }
inline bool is_space(char c) { return is_blank(c) || is_newline(c); }

inline char ascii_lower(char c) { return (c >= 'A' && c <= 'Z') ? char(c - 'A' + 'a') : c; }
inline bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (ascii_lower(a[i]) != ascii_lower(b[i])) return false;
    return true;
}

// A cursor over text that counts lines. Line ends are "\n", "\r\n" and a lone "\r". Optionally a
// comment character (rest of the line ignored) and '\' line continuation (OBJ).
class TextCursor {
public:
    TextCursor(std::string_view text, char comment = 0, bool continuation = false)
        : p_(text.data()), end_(text.data() + text.size()), comment_(comment), continuation_(continuation) {}

    const char* pos() const { return p_; }
    const char* end() const { return end_; }
    size_t line() const { return line_; }
    bool eof() const { return p_ == end_; }
    size_t remaining() const { return size_t(end_ - p_); }

    // Skips blanks within the line (and line continuations when enabled).
    void skip_blanks() {
        for (;;) {
            while (p_ != end_ && is_blank(*p_)) ++p_;
            if (continuation_ && p_ != end_ && *p_ == '\\' && continues_line(p_ + 1)) {
                ++p_;
                consume_newline();
                continue;
            }
            return;
        }
    }
    // True at a line end, at a comment or at the end of the text (after skip_blanks()).
    bool at_line_end() const { return p_ == end_ || is_newline(*p_) || (comment_ != 0 && *p_ == comment_); }
    // Moves past the end of the current line (continued lines included).
    void next_line() {
        while (p_ != end_) {
            char c = *p_;
            if (is_newline(c)) {
                consume_newline();
                return;
            }
            if (continuation_ && c == '\\' && continues_line(p_ + 1)) {
                ++p_;
                consume_newline();
                continue;
            }
            ++p_;
        }
    }
    // Skips whitespace, line ends and comments: positions at the next token (or the end).
    void skip_space() {
        for (;;) {
            skip_blanks();
            if (p_ == end_) return;
            if (is_newline(*p_)) {
                consume_newline();
            } else if (comment_ != 0 && *p_ == comment_) {
                next_line();
            } else {
                return;
            }
        }
    }
    // The next token (run of non-space characters, stopping at a comment); empty at the end.
    std::string_view token() {
        skip_space();
        const char* s = p_;
        while (p_ != end_ && !is_space(*p_) && !(comment_ != 0 && *p_ == comment_)) ++p_;
        return std::string_view(s, size_t(p_ - s));
    }
    // A token must end here: at a space, a comment or the end.
    bool at_delimiter(const char* q) const {
        return q == end_ || is_space(*q) || (comment_ != 0 && *q == comment_) ||
               (continuation_ && *q == '\\' && continues_line(q + 1));
    }
    // Reads a number that must form a whole token; false (cursor unchanged) if there is none.
    bool read_double(double& out) {
        skip_space();
        const char* q = parse_double(p_, end_, out);
        if (!q || !at_delimiter(q)) return false;
        p_ = q;
        return true;
    }
    bool read_int(long long& out) {
        skip_space();
        const char* q = parse_int(p_, end_, out);
        if (!q || !at_delimiter(q)) return false;
        p_ = q;
        return true;
    }
    // Same, but within the current line only.
    bool read_double_inline(double& out) {
        skip_blanks();
        const char* q = parse_double(p_, end_, out);
        if (!q || !at_delimiter(q)) return false;
        p_ = q;
        return true;
    }
    // The text of the token at the cursor, for messages.
    std::string_view peek_token() const {
        const char* s = p_;
        while (s != end_ && is_space(*s)) ++s;
        const char* e = s;
        while (e != end_ && !is_space(*e) && size_t(e - s) < 40) ++e;
        return std::string_view(s, size_t(e - s));
    }
    void advance(const char* q) { p_ = q; }

private:
    bool continues_line(const char* q) const {
        while (q != end_ && is_blank(*q)) ++q;  // "\   \n" too
        return q != end_ && is_newline(*q);
    }
    // At a newline (possibly after blanks when called after a continuation): consume it.
    void consume_newline() {
        while (p_ != end_ && is_blank(*p_)) ++p_;
        if (p_ == end_) return;
        if (*p_ == '\r') {
            ++p_;
            if (p_ != end_ && *p_ == '\n') ++p_;
        } else if (*p_ == '\n') {
            ++p_;
        }
        ++line_;
    }

    const char* p_;
    const char* end_;
    size_t line_ = 1;
    char comment_;
    bool continuation_;
};

// Rejects text that is really UTF-16/UTF-32 or binary (NUL bytes near the start) and skips a UTF-8
// byte order mark. what names the format for the message, e.g. "OBJ".
std::string_view check_text(const std::string& path, std::string_view data, const char* what);

// ---- binary access -------------------------------------------------------------------------------

inline bool host_is_big_endian() {
    const uint16_t one = 1;
    unsigned char b;
    std::memcpy(&b, &one, 1);
    return b == 0;
}

// Loads a T stored at p (any alignment) in little (big = false) or big endian byte order.
template <typename T>
inline T load(const unsigned char* p, bool big = false) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, p, sizeof(T));
    if (big != host_is_big_endian()) {
        for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
}

// Appends T in little endian byte order.
template <typename T>
inline void append_le(std::string& out, T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (host_is_big_endian()) {
        for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

// Reads fixed-size values from a byte range; every read is checked against the end.
class ByteReader {
public:
    ByteReader(const unsigned char* begin, const unsigned char* end, bool big_endian)
        : p_(begin), end_(end), big_(big_endian) {}
    size_t remaining() const { return size_t(end_ - p_); }
    bool has(size_t n) const { return remaining() >= n; }
    const unsigned char* pos() const { return p_; }
    bool big_endian() const { return big_; }
    // Callers check has() first.
    template <typename T>
    T read_unchecked() {
        T v = load<T>(p_, big_);
        p_ += sizeof(T);
        return v;
    }
    void skip_unchecked(size_t n) { p_ += n; }

private:
    const unsigned char* p_;
    const unsigned char* end_;
    bool big_;
};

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
