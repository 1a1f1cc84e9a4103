// Private to src/io: scanning text formats (OBJ, PLY headers and ASCII bodies, OFF, ASCII STL)
// without a locale or allocation: numbers, blanks and a cursor that counts lines for messages.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "pmtok/error.hpp"
#include "util/ascii.hpp"

namespace pmtok::io {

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

using ascii::iequals;
using ascii::is_blank;
using ascii::is_newline;
using ascii::is_space;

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

}  // namespace pmtok::io
