#include "tokens/npy_header.hpp"

#include <cctype>
#include <limits>

#include "pmtok/error.hpp"

namespace pmtok {
namespace {

class DictParser {
public:
    DictParser(const std::string& text, const std::string& name) : s_(text), name_(name) {}

    NpyHeader parse() {
        NpyHeader h;
        bool seen_descr = false, seen_order = false, seen_shape = false;
        skip_ws();
        expect('{');
        for (;;) {
            skip_ws();
            if (peek() == '}') {
                ++i_;
                break;
            }
            const std::string key = parse_string();
            skip_ws();
            expect(':');
            skip_ws();
            if (key == "descr") {
                if (seen_descr) bad("duplicate key 'descr'");
                seen_descr = true;
                h.descr = parse_string();
            } else if (key == "fortran_order") {
                if (seen_order) bad("duplicate key 'fortran_order'");
                seen_order = true;
                h.fortran_order = parse_bool();
            } else if (key == "shape") {
                if (seen_shape) bad("duplicate key 'shape'");
                seen_shape = true;
                h.shape = parse_tuple();
            } else {
                bad("unexpected key '" + key + "'");
            }
            skip_ws();
            if (peek() == ',') {
                ++i_;
                continue;
            }
            skip_ws();
            if (peek() != '}') bad("expected ',' or '}'");
        }
        while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
        if (i_ != s_.size()) bad("unexpected characters after the dictionary");
        if (!seen_descr) bad("missing key 'descr'");
        if (!seen_order) bad("missing key 'fortran_order'");
        if (!seen_shape) bad("missing key 'shape'");
        return h;
    }

private:
    [[noreturn]] void bad(const std::string& what) const {
        throw Error(ErrorKind::parse, name_ + ": npy header: " + what);
    }
    char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
    void skip_ws() {
        while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t')) ++i_;
    }
    void expect(char c) {
        if (peek() != c) bad(std::string("expected '") + c + "'");
        ++i_;
    }
    std::string parse_string() {
        const char q = peek();
        if (q != '\'' && q != '"') bad("expected a quoted string");
        ++i_;
        const size_t start = i_;
        while (i_ < s_.size() && s_[i_] != q) {
            if (s_[i_] == '\\' || s_[i_] == '\n') bad("unsupported character in a string");
            ++i_;
        }
        if (i_ == s_.size()) bad("unterminated string");
        return s_.substr(start, i_++ - start);
    }
    bool parse_bool() {
        if (s_.compare(i_, 4, "True") == 0) return i_ += 4, true;
        if (s_.compare(i_, 5, "False") == 0) return i_ += 5, false;
        bad("expected True or False");
    }
    uint64_t parse_uint() {
        if (!std::isdigit(static_cast<unsigned char>(peek()))) bad("expected a non-negative integer in 'shape'");
        uint64_t v = 0;
        while (std::isdigit(static_cast<unsigned char>(peek()))) {
            const uint64_t d = uint64_t(s_[i_++] - '0');
            if (v > (std::numeric_limits<uint64_t>::max() - d) / 10) bad("a dimension in 'shape' overflows");
            v = v * 10 + d;
        }
        if (peek() == 'L') ++i_;  // Python 2 longs
        return v;
    }
    std::vector<uint64_t> parse_tuple() {
        expect('(');
        std::vector<uint64_t> dims;
        skip_ws();
        if (peek() == ')') {
            ++i_;
            return dims;
        }
        for (;;) {
            skip_ws();
            dims.push_back(parse_uint());
            skip_ws();
            if (peek() == ',') {
                ++i_;
                skip_ws();
                if (peek() == ')') {
                    ++i_;
                    return dims;
                }
                continue;
            }
            if (peek() == ')') {
                if (dims.size() == 1) bad("'shape' is not a tuple (a 1-tuple needs a trailing comma)");
                ++i_;
                return dims;
            }
            bad("expected ',' or ')' in 'shape'");
        }
    }

    const std::string& s_;
    const std::string& name_;
    size_t i_ = 0;
};

}  // namespace

NpyHeader parse_npy_header(const std::string& text, const std::string& name) { return DictParser(text, name).parse(); }

}  // namespace pmtok
