#include "pmtok/token_file.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>

#include "pmtok/error.hpp"
#include "pmtok/prepare.hpp"
#include "tokens/npy_header.hpp"
#include "util/ascii.hpp"
#include "util/json_depth.hpp"
#include "util/read_file.hpp"

namespace pmtok {

namespace fs = std::filesystem;

namespace {

constexpr char kFormatName[] = "pmtok.tokens";
// A file of compact layout 2 (compact-v2) or 3 (compact) has that version, so an older pmtok that does
// not know the layout refuses it by its version rather than misreading it (0.3.0 reads version 1,
// 1.0.0 versions 1 and 2); every other file is version 1.
constexpr uint64_t kMaxFormatVersion = 3;
uint64_t format_version(Scheme scheme) { return std::max<uint64_t>(1, compact_layout_of(scheme)); }

[[noreturn]] void fail(ErrorKind kind, const std::string& name, const std::string& what) {
    throw Error(kind, name + ": " + what);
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

std::vector<Token> parse_txt(const std::string& bytes, const std::string& name) {
    std::vector<Token> tokens;
    size_t i = 0, line = 1;
    while (i < bytes.size()) {
        if (ascii::is_space(bytes[i])) {
            if (bytes[i] == '\n') ++line;
            ++i;
            continue;
        }
        const size_t start = i;
        while (i < bytes.size() && !ascii::is_space(bytes[i])) ++i;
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
    const uint64_t version = format_version(f.vocab.scheme);
    out += "  \"version\": " + std::to_string(version) + ",\n";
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
    const uint64_t version = j["version"].get<uint64_t>();
    if (version < 1 || version > kMaxFormatVersion)
        fail(ErrorKind::parse, name,
             "unsupported token file version " + j["version"].dump() + " (this pmtok reads versions 1 to " +
                 std::to_string(kMaxFormatVersion) + ")");
    TokenFile f;
    if (!j.contains("vocabulary") || !j["vocabulary"].is_object()) fail(ErrorKind::parse, name, "missing 'vocabulary'");
    try {
        f.vocab = Vocabulary::from_json(j["vocabulary"].dump());
        f.vocab.validate();
    } catch (const Error& e) {
        fail(ErrorKind::parse, name, e.what());
    }
    if (version != format_version(f.vocab.scheme))
        fail(ErrorKind::parse, name,
             "token file version " + std::to_string(version) + " does not match its vocabulary (" +
                 to_string(f.vocab.scheme) + "): version 3 is compact layout 3, 2 compact layout 2, 1 every other");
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
            fail(ErrorKind::parse, name,
                 "token " + std::to_string(i) + " (" + t.dump() + ") is not a non-negative integer");
        const uint64_t v = t.get<uint64_t>();
        if (v > 65535)
            fail(ErrorKind::parse, name, "token " + std::to_string(i) + " " + std::to_string(v) + " exceeds 65535");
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
        measure_tokens(f.stats, f.tokens, f.vocab);
        f.has_stats = true;
    }
    return f;
}

// The first token of a txt or npy file names its scheme and compact layout (scheme_of): each has its own <bos>.
Vocabulary vocabulary_of_bare_tokens(const std::vector<Token>& tokens, const std::string& name, uint32_t bins) {
    try {
        return vocabulary_of(tokens, bins);
    } catch (const Error& e) {
        fail(ErrorKind::invalid_argument, name, e.what());
    }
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
    const std::string n = ascii::lower(name);
    if (n == "json") return TokenFormat::json;
    if (n == "txt") return TokenFormat::txt;
    if (n == "npy") return TokenFormat::npy;
    throw Error(ErrorKind::invalid_argument, "unknown token format '" + name + "' (json, txt or npy)");
}

TokenFormat token_format_from_path(const std::string& path, TokenFormat fallback) {
    const std::string ext = ascii::lower(fs::path(path).extension().string());
    if (ext == ".json") return TokenFormat::json;
    if (ext == ".txt") return TokenFormat::txt;
    if (ext == ".npy") return TokenFormat::npy;
    return fallback;
}

std::string format_token_file(const TokenFile& file, TokenFormat format) {
    switch (format) {
        case TokenFormat::json: return json_bytes(file);
        case TokenFormat::txt: return txt_bytes(file.tokens);
        case TokenFormat::npy: return npy_bytes_u16(file.tokens);
    }
    throw Error(ErrorKind::invalid_argument, "unknown token format");
}

void write_token_file(const std::string& path, const TokenFile& file, TokenFormat format) {
    write_file_or_stdout(path, format_token_file(file, format));
}

TokenFormat detect_token_format(const std::string& bytes) {
    if (bytes.compare(0, kNpyMagic.size(), kNpyMagic) == 0) return TokenFormat::npy;
    size_t i = 0;
    if (bytes.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;  // a UTF-8 byte order mark
    while (i < bytes.size() && ascii::is_space(bytes[i])) ++i;
    if (i < bytes.size() && bytes[i] == '{') return TokenFormat::json;
    return TokenFormat::txt;
}

TokenFile parse_token_file(const std::string& bytes, const std::string& name, uint32_t bins) {
    if (bins < kMinBins || bins > kMaxBins)
        throw Error(ErrorKind::invalid_argument, name + ": bins " + std::to_string(bins) + " outside [" +
                                                     std::to_string(kMinBins) + ", " + std::to_string(kMaxBins) + "]");
    switch (detect_token_format(bytes)) {
        case TokenFormat::json: return parse_json(bytes, name);
        case TokenFormat::npy:
        case TokenFormat::txt: {
            TokenFile f;
            f.tokens =
                detect_token_format(bytes) == TokenFormat::npy ? parse_npy_u16(bytes, name) : parse_txt(bytes, name);
            f.vocab = vocabulary_of_bare_tokens(f.tokens, name, bins);
            return f;
        }
    }
    throw Error(ErrorKind::parse, name + ": unknown token file format");
}

TokenFile read_token_file(const std::string& path, uint32_t bins) {
    return parse_token_file(read_file(path), path, bins);
}

}  // namespace pmtok
