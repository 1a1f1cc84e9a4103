#include "pmtok/token_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <sstream>

#include "pmtok/error.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/atomic_file.hpp"
#include "util/json_depth.hpp"

namespace pmtok {

namespace fs = std::filesystem;

namespace {

constexpr char kFormatName[] = "pmtok.tokens";
constexpr int kFormatVersion = 1;
constexpr char kNpyMagic[] = "\x93NUMPY";
constexpr size_t kNpyMagicLen = 6;
constexpr size_t kNpyAlign = 64;

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

[[noreturn]] void fail(ErrorKind kind, const std::string& name, const std::string& what) {
    throw Error(kind, name + ": " + what);
}

// ---- writing files atomically ------------------------------------------------------------------

void write_stdout(const std::string& bytes) {
    std::cout.flush();
    if (!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size())
        throw Error(ErrorKind::io, std::string("-: cannot write to stdout: ") + std::strerror(errno));
    if (std::fflush(stdout) != 0)
        throw Error(ErrorKind::io, std::string("-: cannot write to stdout: ") + std::strerror(errno));
}

void write_atomically(const std::string& path, const std::string& bytes) {
    if (path == "-") return write_stdout(bytes);
    write_file_atomically(path, bytes);
}

std::string read_all(const std::string& path) {
    if (path == "-") {
        std::string bytes((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
        if (std::cin.bad()) fail(ErrorKind::io, path, "cannot read stdin");
        return bytes;
    }
    std::error_code ec;
    if (fs::is_directory(path, ec)) fail(ErrorKind::io, path, "is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(ErrorKind::io, path, std::string("cannot open: ") + std::strerror(errno));
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) fail(ErrorKind::io, path, "read failed");
    return bytes;
}

// ---- npy -----------------------------------------------------------------------------------------

template <class T>
std::string npy_bytes(const std::vector<T>& values, const char* descr) {
    // The dictionary as NumPy's format.py writes it: keys sorted, repr'ed values, a trailing ", ".
    std::string dict = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" +
                       std::to_string(values.size()) + ",), }";
    // NumPy leaves room to grow the first axis in place (GROWTH_AXIS_MAX_DIGITS = 21).
    const size_t digits = std::to_string(values.size()).size();
    if (digits < 21) dict.append(21 - digits, ' ');
    // Version 1.0 stores the header length in 2 bytes; 2.0 in 4.
    int major = 1;
    size_t prefix = kNpyMagicLen + 2 + 2;
    size_t hlen = dict.size() + 1;  // + '\n'
    size_t pad = kNpyAlign - (prefix + hlen) % kNpyAlign;
    if (hlen + pad > 65535) {
        major = 2;
        prefix = kNpyMagicLen + 2 + 4;
        pad = kNpyAlign - (prefix + hlen) % kNpyAlign;
    }
    const size_t header_len = hlen + pad;
    std::string out;
    out.reserve(prefix + header_len + values.size() * sizeof(T));
    out.append(kNpyMagic, kNpyMagicLen);
    out.push_back(char(major));
    out.push_back(0);
    const int len_bytes = major == 1 ? 2 : 4;
    for (int i = 0; i < len_bytes; ++i) out.push_back(char((header_len >> (8 * i)) & 0xff));
    out += dict;
    out.append(pad, ' ');
    out.push_back('\n');
    for (const T v : values)
        for (size_t i = 0; i < sizeof(T); ++i) out.push_back(char((uint64_t(v) >> (8 * i)) & 0xff));
    return out;
}

// A strict reader of the header dictionary: a Python dict literal whose keys are strings and whose
// values are strings, True/False, or tuples of non-negative integers.
struct NpyHeader {
    std::string descr;
    bool fortran_order = true;
    std::vector<uint64_t> shape;
};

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
    [[noreturn]] void bad(const std::string& what) const { fail(ErrorKind::parse, name_, "npy header: " + what); }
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

template <class T>
std::vector<T> parse_npy(const std::string& bytes, const std::string& name, const char* descr) {
    if (bytes.size() < kNpyMagicLen || bytes.compare(0, kNpyMagicLen, kNpyMagic, kNpyMagicLen) != 0)
        fail(ErrorKind::parse, name, "not an npy file (bad magic)");
    if (bytes.size() < kNpyMagicLen + 2) fail(ErrorKind::parse, name, "npy file truncated in the version");
    const unsigned major = static_cast<unsigned char>(bytes[6]), minor = static_cast<unsigned char>(bytes[7]);
    if ((major != 1 && major != 2 && major != 3) || minor != 0)
        fail(ErrorKind::parse, name,
             "unsupported npy format version " + std::to_string(major) + "." + std::to_string(minor));
    const size_t len_bytes = major == 1 ? 2 : 4;
    const size_t prefix = kNpyMagicLen + 2 + len_bytes;
    if (bytes.size() < prefix) fail(ErrorKind::parse, name, "npy file truncated in the header length");
    size_t header_len = 0;
    for (size_t i = 0; i < len_bytes; ++i) header_len |= size_t(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    if (bytes.size() - prefix < header_len)
        fail(ErrorKind::parse, name,
             "npy header truncated (" + std::to_string(header_len) + " bytes announced, " +
                 std::to_string(bytes.size() - prefix) + " present)");
    const std::string header = bytes.substr(prefix, header_len);
    if (header.empty() || header.back() != '\n') fail(ErrorKind::parse, name, "npy header does not end with a newline");
    if (major != 3)
        for (const char c : header)
            if (static_cast<unsigned char>(c) >= 0x80) fail(ErrorKind::parse, name, "npy header is not ASCII");
    const NpyHeader h = DictParser(header, name).parse();
    if (h.descr != descr)
        fail(ErrorKind::parse, name, "npy dtype is '" + h.descr + "', expected '" + descr + "'");
    if (h.fortran_order) fail(ErrorKind::parse, name, "npy array is in Fortran order");
    if (h.shape.size() != 1)
        fail(ErrorKind::parse, name, "npy array has " + std::to_string(h.shape.size()) + " dimensions, expected 1");
    const uint64_t count = h.shape[0];
    const size_t data_bytes = bytes.size() - prefix - header_len;
    if (count > data_bytes / sizeof(T))
        fail(ErrorKind::parse, name,
             "npy data truncated: shape says " + std::to_string(count) + " items, the file holds " +
                 std::to_string(data_bytes) + " bytes");
    if (count * sizeof(T) != data_bytes)
        fail(ErrorKind::parse, name,
             "npy file has " + std::to_string(data_bytes - count * sizeof(T)) + " bytes after the data");
    std::vector<T> out(static_cast<size_t>(count));
    const unsigned char* p = reinterpret_cast<const unsigned char*>(bytes.data()) + prefix + header_len;
    for (size_t i = 0; i < out.size(); ++i) {
        uint64_t v = 0;
        for (size_t b = 0; b < sizeof(T); ++b) v |= uint64_t(p[i * sizeof(T) + b]) << (8 * b);
        out[i] = T(v);
    }
    return out;
}

// ---- txt -----------------------------------------------------------------------------------------

std::string txt_bytes(const std::vector<Token>& tokens) {
    std::string out;
    out.reserve(tokens.size() * 4 + 1);
    for (size_t i = 0; i < tokens.size(); ++i) {
        if (i) out.push_back(' ');
        out += std::to_string(tokens[i]);
    }
    out.push_back('\n');
    return out;
}

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

std::vector<Token> parse_txt(const std::string& bytes, const std::string& name) {
    std::vector<Token> tokens;
    size_t i = 0, line = 1;
    while (i < bytes.size()) {
        if (is_blank(bytes[i])) {
            if (bytes[i] == '\n') ++line;
            ++i;
            continue;
        }
        const size_t start = i;
        while (i < bytes.size() && !is_blank(bytes[i])) ++i;
        const std::string word = bytes.substr(start, i - start);
        const auto where = [&] {
            return "token " + std::to_string(tokens.size()) + " (line " + std::to_string(line) + ")";
        };
        const auto shown = [&] { return word.size() > 20 ? word.substr(0, 20) + "..." : word; };
        const bool digits = std::all_of(word.begin(), word.end(), [](char c) { return c >= '0' && c <= '9'; });
        if (!digits) {
            const bool binary = std::any_of(word.begin(), word.end(), [](char c) {
                const unsigned char u = static_cast<unsigned char>(c);
                return u < 0x20 || u == 0x7f;
            });
            if (binary || (tokens.empty() && !word.empty() && static_cast<unsigned char>(word[0]) == 0x93))
                fail(ErrorKind::parse, name, "binary data that is neither an npy file (bad magic) nor text");
            fail(ErrorKind::parse, name, where() + " '" + shown() + "' is not a non-negative integer");
        }
        uint32_t value = 0;  // leading zeros are fine; the check runs as digits come, so length cannot overflow
        for (char c : word)
            if ((value = value * 10 + uint32_t(c - '0')) > 65535)
                fail(ErrorKind::parse, name, where() + " " + shown() + " exceeds 65535");
        tokens.push_back(Token(value));
    }
    if (tokens.empty()) fail(ErrorKind::parse, name, "no tokens in the file");
    return tokens;
}

// ---- json ----------------------------------------------------------------------------------------

std::string json_bytes(const TokenFile& f) {
    // Pretty-printed header fields, and the token array on one line (one token per line would make
    // files unreadable).
    std::string out = "{\n";
    out += "  \"format\": \"" + std::string(kFormatName) + "\",\n";
    out += "  \"version\": " + std::to_string(kFormatVersion) + ",\n";
    out += "  \"vocabulary\": " + nlohmann::ordered_json::parse(f.vocab.to_json()).dump() + ",\n";
    // Free text from the caller: bytes that are not UTF-8 become U+FFFD rather than an exception.
    auto text = [](const std::string& t) {
        return nlohmann::json(t).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    };
    out += "  \"source\": " + text(f.source) + ",\n";
    if (!f.encoder.empty()) out += "  \"encoder\": " + text(f.encoder) + ",\n";
    if (f.has_stats) out += "  \"stats\": " + f.stats.to_json() + ",\n";
    out += "  \"tokens\": [";
    for (size_t i = 0; i < f.tokens.size(); ++i) {
        if (i) out += ", ";
        out += std::to_string(f.tokens[i]);
    }
    out += "]\n}\n";
    return out;
}

size_t get_count(const nlohmann::json& obj, const char* key, const std::string& name, const char* where) {
    if (!obj.contains(key)) fail(ErrorKind::parse, name, std::string("missing '") + where + key + "'");
    const nlohmann::json& v = obj[key];
    if (!v.is_number_unsigned())
        fail(ErrorKind::parse, name, std::string("'") + where + key + "' is not a non-negative integer");
    return v.get<size_t>();
}

TokenFile parse_json(const std::string& bytes, const std::string& name) {
    check_json_depth(bytes, name);
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(bytes);
    } catch (const nlohmann::json::exception& e) {
        fail(ErrorKind::parse, name, std::string("malformed JSON: ") + e.what());
    }
    if (!j.is_object()) fail(ErrorKind::parse, name, "not a JSON object");
    if (!j.contains("format") || !j["format"].is_string() || j["format"].get<std::string>() != kFormatName)
        fail(ErrorKind::parse, name, std::string("not a token file ('format' is not \"") + kFormatName + "\")");
    if (!j.contains("version") || !j["version"].is_number_unsigned())
        fail(ErrorKind::parse, name, "missing or invalid 'version'");
    if (j["version"].get<uint64_t>() != uint64_t(kFormatVersion))
        fail(ErrorKind::parse, name,
             "unsupported token file version " + j["version"].dump() + " (this pmtok reads version " +
                 std::to_string(kFormatVersion) + ")");
    TokenFile f;
    if (!j.contains("vocabulary") || !j["vocabulary"].is_object()) fail(ErrorKind::parse, name, "missing 'vocabulary'");
    try {
        f.vocab = Vocabulary::from_json(j["vocabulary"].dump());
        f.vocab.validate();
    } catch (const Error& e) {
        fail(ErrorKind::parse, name, e.what());
    }
    if (j.contains("source")) {
        if (!j["source"].is_string()) fail(ErrorKind::parse, name, "'source' is not a string");
        f.source = j["source"].get<std::string>();
    }
    if (j.contains("encoder")) {
        if (!j["encoder"].is_string()) fail(ErrorKind::parse, name, "'encoder' is not a string");
        f.encoder = j["encoder"].get<std::string>();
    }
    if (!j.contains("tokens") || !j["tokens"].is_array()) fail(ErrorKind::parse, name, "missing 'tokens' array");
    const nlohmann::json& tokens = j["tokens"];
    f.tokens.reserve(tokens.size());
    for (size_t i = 0; i < tokens.size(); ++i) {
        const nlohmann::json& t = tokens[i];
        if (!t.is_number_unsigned())
            fail(ErrorKind::parse, name, "token " + std::to_string(i) + " (" + t.dump() + ") is not a non-negative integer");
        const uint64_t v = t.get<uint64_t>();
        if (v > 65535) fail(ErrorKind::parse, name, "token " + std::to_string(i) + " " + std::to_string(v) + " exceeds 65535");
        f.tokens.push_back(Token(v));
    }
    if (j.contains("stats") && !j["stats"].is_null()) {
        const nlohmann::json& s = j["stats"];
        if (!s.is_object()) fail(ErrorKind::parse, name, "'stats' is not an object");
        f.stats.faces = get_count(s, "faces", name, "stats.");
        f.stats.base_faces = get_count(s, "base_faces", name, "stats.");
        f.stats.vsplits = get_count(s, "vsplits", name, "stats.");
        f.stats.boundary_vsplits = get_count(s, "boundary_vsplits", name, "stats.");
        f.stats.dropped_vsplits = get_count(s, "dropped_vsplits", name, "stats.");
        f.stats.tokens = get_count(s, "tokens", name, "stats.");
        if (f.stats.boundary_vsplits > f.stats.vsplits)
            fail(ErrorKind::parse, name, "stats.boundary_vsplits exceeds stats.vsplits");
        if (f.stats.tokens != f.tokens.size())
            fail(ErrorKind::parse, name,
                 "stats.tokens is " + std::to_string(f.stats.tokens) + " but the file has " +
                     std::to_string(f.tokens.size()) + " tokens");
        f.has_stats = true;
    }
    return f;
}

}  // namespace

const char* to_string(TokenFormat format) {
    switch (format) {
        case TokenFormat::json: return "json";
        case TokenFormat::txt: return "txt";
        case TokenFormat::npy: return "npy";
    }
    return "unknown";
}

TokenFormat token_format_from_string(const std::string& name) {
    const std::string n = lower(name);
    if (n == "json") return TokenFormat::json;
    if (n == "txt") return TokenFormat::txt;
    if (n == "npy") return TokenFormat::npy;
    throw Error(ErrorKind::invalid_argument, "unknown token format '" + name + "' (json, txt or npy)");
}

TokenFormat token_format_from_path(const std::string& path, TokenFormat fallback) {
    const std::string ext = lower(fs::path(path).extension().string());
    if (ext == ".json") return TokenFormat::json;
    if (ext == ".txt") return TokenFormat::txt;
    if (ext == ".npy") return TokenFormat::npy;
    return fallback;
}

std::string format_token_file(const TokenFile& file, TokenFormat format) {
    switch (format) {
        case TokenFormat::json: return json_bytes(file);
        case TokenFormat::txt: return txt_bytes(file.tokens);
        case TokenFormat::npy: return npy_bytes(file.tokens, "<u2");
    }
    throw Error(ErrorKind::invalid_argument, "unknown token format");
}

void write_token_file(const std::string& path, const TokenFile& file, TokenFormat format) {
    write_atomically(path, format_token_file(file, format));
}

TokenFormat detect_token_format(const std::string& bytes) {
    if (bytes.compare(0, kNpyMagicLen, kNpyMagic, kNpyMagicLen) == 0) return TokenFormat::npy;
    size_t i = 0;
    if (bytes.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;  // a UTF-8 byte order mark
    while (i < bytes.size() && is_blank(bytes[i])) ++i;
    if (i < bytes.size() && bytes[i] == '{') return TokenFormat::json;
    return TokenFormat::txt;
}

TokenFile parse_token_file(const std::string& bytes, const std::string& name, uint32_t bins) {
    if (bins < kMinBins || bins > kMaxBins)
        throw Error(ErrorKind::invalid_argument, name + ": bins " + std::to_string(bins) + " outside [" +
                                                     std::to_string(kMinBins) + ", " + std::to_string(kMaxBins) + "]");
    switch (detect_token_format(bytes)) {
        case TokenFormat::json: return parse_json(bytes, name);
        case TokenFormat::npy: {
            TokenFile f;
            f.vocab = Vocabulary::reference(bins);
            f.tokens = parse_npy<uint16_t>(bytes, name, "<u2");
            return f;
        }
        case TokenFormat::txt: {
            TokenFile f;
            f.vocab = Vocabulary::reference(bins);
            f.tokens = parse_txt(bytes, name);
            return f;
        }
    }
    throw Error(ErrorKind::parse, name + ": unknown token file format");
}

TokenFile read_token_file(const std::string& path, uint32_t bins) {
    return parse_token_file(read_all(path), path, bins);
}

std::string npy_bytes_u16(const std::vector<uint16_t>& values) { return npy_bytes(values, "<u2"); }
std::string npy_bytes_u64(const std::vector<uint64_t>& values) { return npy_bytes(values, "<u8"); }
void write_npy_u16(const std::string& path, const std::vector<uint16_t>& values) {
    write_atomically(path, npy_bytes_u16(values));
}
void write_npy_u64(const std::string& path, const std::vector<uint64_t>& values) {
    write_atomically(path, npy_bytes_u64(values));
}
std::vector<uint16_t> parse_npy_u16(const std::string& bytes, const std::string& name) {
    return parse_npy<uint16_t>(bytes, name, "<u2");
}
std::vector<uint64_t> parse_npy_u64(const std::string& bytes, const std::string& name) {
    return parse_npy<uint64_t>(bytes, name, "<u8");
}
std::vector<uint16_t> read_npy_u16(const std::string& path) { return parse_npy_u16(read_all(path), path); }
std::vector<uint64_t> read_npy_u64(const std::string& path) { return parse_npy_u64(read_all(path), path); }

}  // namespace pmtok
