// JSON parsers, and the values they build, recurse once per level of nesting: a few hundred kilobytes
// of '[' overflow the stack. Every JSON text pmtok reads is checked with this first.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "pmtok/error.hpp"

namespace pmtok {

// Deeper than any token file, vocabulary or glTF document needs (glTF's own nesting is under 10).
constexpr size_t kMaxJsonDepth = 256;

// True when no array or object in `text` is nested deeper than `limit` (brackets inside strings do
// not count). Malformed text is left for the parser to report.
inline bool json_depth_within(std::string_view text, size_t limit = kMaxJsonDepth) {
    size_t depth = 0;
    bool in_string = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\') ++i;
            else if (c == '"') in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '[' || c == '{') {
            if (++depth > limit) return false;
        } else if ((c == ']' || c == '}') && depth > 0) {
            --depth;
        }
    }
    return true;
}

// Throws Error(parse) "<name>: JSON nested deeper than 256 levels" unless json_depth_within(text).
inline void check_json_depth(std::string_view text, const std::string& name) {
    if (!json_depth_within(text))
        throw Error(ErrorKind::parse, name + ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
}

}  // namespace pmtok
