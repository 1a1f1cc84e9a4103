#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>

#include "pmtok/error.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/tokens.hpp"
#include "util/json_depth.hpp"

namespace pmtok {

const char* to_string(Scheme scheme) {
    switch (scheme) {
        case Scheme::vertexregen: return "vertexregen";
        case Scheme::compact: return "compact";
        case Scheme::compact_v1: return "compact-v1";
        case Scheme::compact_v2: return "compact-v2";
    }
    return "unknown";
}

Scheme scheme_from_string(const std::string& name) {
    if (name == "vertexregen") return Scheme::vertexregen;
    if (name == "compact") return Scheme::compact;
    if (name == "compact-v1") return Scheme::compact_v1;
    if (name == "compact-v2") return Scheme::compact_v2;
    throw Error(ErrorKind::invalid_argument,
                "unknown token scheme '" + name + "' (vertexregen, compact, compact-v1 or compact-v2)");
}

const std::vector<Scheme>& all_schemes() {
    static const std::vector<Scheme> schemes{Scheme::vertexregen, Scheme::compact, Scheme::compact_v1,
                                             Scheme::compact_v2};
    return schemes;
}

std::optional<Scheme> scheme_of(const std::vector<Token>& tokens) {
    if (tokens.empty()) return std::nullopt;
    // <bos> does not depend on bins; 128 is any valid count.
    for (Scheme s : all_schemes())
        if (tokens[0] == Vocabulary::for_scheme(s, 128).bos) return s;
    return std::nullopt;
}

Vocabulary vocabulary_of(const std::vector<Token>& tokens, uint32_t bins, std::optional<Scheme> given) {
    const std::optional<Scheme> named = scheme_of(tokens);
    if (given && named && *given != *named)
        throw Error(ErrorKind::invalid_argument, std::string("tokens: token 0 (id ") + std::to_string(tokens[0]) +
                                                     ") is the " + to_string(*named) + " <bos>, but scheme " +
                                                     to_string(*given) + " was given");
    return Vocabulary::for_scheme(given ? *given : named.value_or(Scheme::vertexregen), bins);
}

namespace {
// The compact layout's constants (docs/format.md): a digit base that writes vertex numbers below
// 65536 in two tokens and the (l, r) pair of a vertex of degree up to 16 in one, and offsets up to
// 4 cells per axis (77% of t on the dev corpus).
constexpr uint32_t kCompactDigitBase = 256;
constexpr uint32_t kCompactDeltaRadius = 4;
constexpr uint32_t kCompactCoarseRadius = 1;  // blocks of 9 cells: t within 13 cells of the anchor in 2 tokens (93%)
}  // namespace

uint32_t compact_layout_of(Scheme scheme) {
    switch (scheme) {
        case Scheme::compact: return 3;
        case Scheme::compact_v2: return 2;
        case Scheme::compact_v1: return 1;
        case Scheme::vertexregen: break;
    }
    return 0;
}

namespace {
// The compact token kinds from <bos> `bos` on: coordinates, low and high digits, offsets, blocks.
Vocabulary compact_layout(Scheme scheme, uint32_t bins, Token bos) {
    Vocabulary v;
    v.scheme = scheme;
    v.bins = bins;
    v.bos = bos;
    v.coord_offset = Token(bos + 1);
    v.digit_base = kCompactDigitBase;
    v.delta_radius = kCompactDeltaRadius;
    v.coarse_radius = kCompactCoarseRadius;
    const uint32_t low = v.coord_offset + bins, high = low + v.digit_base, delta = high + v.digit_base,
                   coarse = delta + v.delta_count();
    if (coarse + v.coarse_count() > 65536)
        throw Error(ErrorKind::invalid_argument,
                    "vocabulary: the compact scheme's ids exceed 16 bits for " + std::to_string(bins) + " bins");
    v.low_offset = Token(low), v.high_offset = Token(high), v.delta_offset = Token(delta),
    v.coarse_offset = Token(coarse);
    if (size_t(v.joint_offset()) + v.joint_count() > 65536)
        throw Error(ErrorKind::invalid_argument,
                    "vocabulary: the compact scheme's ids exceed 16 bits for " + std::to_string(bins) + " bins");
    v.validate();
    return v;
}
}  // namespace

Vocabulary Vocabulary::compact(uint32_t bins) { return compact_layout(Scheme::compact, bins, 7); }
Vocabulary Vocabulary::compact_v2(uint32_t bins) { return compact_layout(Scheme::compact_v2, bins, 6); }
Vocabulary Vocabulary::compact_v1(uint32_t bins) { return compact_layout(Scheme::compact_v1, bins, 5); }

Vocabulary Vocabulary::for_scheme(Scheme scheme, uint32_t bins) {
    switch (scheme) {
        case Scheme::compact: return compact(bins);
        case Scheme::compact_v1: return compact_v1(bins);
        case Scheme::compact_v2: return compact_v2(bins);
        case Scheme::vertexregen: break;
    }
    return reference(bins);
}

Vocabulary Vocabulary::reference(uint32_t bins) {
    Vocabulary v;
    v.bins = bins;
    v.validate();
    return v;
}

Vocabulary Vocabulary::coordinates_first(uint32_t bins) {
    Vocabulary v;
    v.bins = bins;
    v.coord_offset = 0;
    v.pad = Token(bins), v.bos = Token(bins + 1), v.eos = Token(bins + 2), v.sep = Token(bins + 3),
    v.nil = Token(bins + 4);
    v.validate();
    return v;
}

size_t Vocabulary::size() const {
    const size_t special = std::max<size_t>({size_t(coord_offset) + bins, size_t(pad) + 1, size_t(bos) + 1,
                                             size_t(eos) + 1, size_t(sep) + 1, size_t(nil) + 1});
    if (!is_compact(scheme)) return special;
    return std::max<size_t>({special, size_t(low_offset) + digit_base, size_t(high_offset) + digit_base,
                             size_t(delta_offset) + delta_count(), size_t(coarse_offset) + coarse_count(),
                             size_t(joint_offset()) + joint_count()});
}

void Vocabulary::validate() const {
    if (bins < kMinBins || bins > kMaxBins)
        throw Error(ErrorKind::invalid_argument, "vocabulary: bins " + std::to_string(bins) + " outside [" +
                                                     std::to_string(kMinBins) + ", " + std::to_string(kMaxBins) + "]");
    if (size_t(coord_offset) + bins > 65536)
        throw Error(ErrorKind::invalid_argument, "vocabulary: coordinate ids exceed 16 bits");
    const Token special[] = {pad, bos, eos, sep, nil};
    for (int i = 0; i < 5; ++i) {
        if (is_coord(special[i]))
            throw Error(ErrorKind::invalid_argument, "vocabulary: a special id falls among the coordinates");
        for (int j = 0; j < i; ++j)
            if (special[i] == special[j])
                throw Error(ErrorKind::invalid_argument, "vocabulary: two special tokens share an id");
    }
    if (!is_compact(scheme)) return;
    if (digit_base < 2 || delta_radius < 1 || delta_radius > 15 || coarse_radius < 1 || coarse_radius > 7)
        throw Error(ErrorKind::invalid_argument,
                    "vocabulary: compact digit_base must be >= 2, delta_radius in [1, 15], coarse_radius in [1, 7]");
    // A separate pair number after a short skip is at least joint_pairs(), which the mask checks on
    // its first digit alone; so joint_pairs() is at most one digit, and joint_skips() too. The mask
    // sets a vsplit's joint tokens a word of skips at a time: at most 64 of each.
    if (joint_pairs() > std::min<uint32_t>(digit_base, 64) || joint_skips() > std::min<uint32_t>(digit_base, 64))
        throw Error(ErrorKind::invalid_argument, "vocabulary: the joint tokens' sides exceed 64 or digit_base");
    // The ranges [offset, offset + length) must fit 16 bits and not overlap each other or a special id.
    const std::pair<size_t, size_t> ranges[] = {{coord_offset, bins},
                                                {low_offset, digit_base},
                                                {high_offset, digit_base},
                                                {delta_offset, delta_count()},
                                                {coarse_offset, coarse_count()},
                                                {joint_offset(), joint_count()}};
    for (size_t i = 0; i < 6; ++i) {
        const auto [lo, n] = ranges[i];
        if (lo + n > 65536) throw Error(ErrorKind::invalid_argument, "vocabulary: compact ids exceed 16 bits");
        for (Token t : special)
            if (t >= lo && t < lo + n)
                throw Error(ErrorKind::invalid_argument, "vocabulary: a special id falls in a token range");
        for (size_t j = 0; j < i; ++j)
            if (lo < ranges[j].first + ranges[j].second && ranges[j].first < lo + n)
                throw Error(ErrorKind::invalid_argument, "vocabulary: two compact token ranges overlap");
    }
}

std::string Vocabulary::to_json() const {
    nlohmann::ordered_json j;
    // compact-v1 is written as 0.3.0 wrote it ("compact", no layout) and compact-v2 as 1.0.0 did
    // ("layout": 2), so each reads them too.
    j["scheme"] = is_compact(scheme) ? "compact" : to_string(scheme);
    if (compact_layout_of(scheme) >= 2) j["layout"] = compact_layout_of(scheme);
    j["bins"] = bins;
    j["pad"] = pad, j["bos"] = bos, j["eos"] = eos, j["sep"] = sep, j["nil"] = nil;
    j["coord_offset"] = coord_offset;
    if (is_compact(scheme)) {
        j["digit_base"] = digit_base, j["low_offset"] = low_offset, j["high_offset"] = high_offset;
        j["delta_radius"] = delta_radius, j["delta_offset"] = delta_offset;
        j["coarse_radius"] = coarse_radius, j["coarse_offset"] = coarse_offset;
    }
    if (joint_count())
        j["joint_skips"] = joint_skips(), j["joint_pairs"] = joint_pairs(), j["joint_offset"] = joint_offset();
    j["size"] = size();
    return j.dump();
}

Vocabulary Vocabulary::from_json(const std::string& text) {
    check_json_depth(text, "vocabulary");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw Error(ErrorKind::parse, std::string("vocabulary: ") + e.what());
    }
    Vocabulary v;
    auto field = [&](const char* name, auto& out) {
        if (!j.is_object() || !j.contains(name) || !j[name].is_number_unsigned())
            throw Error(ErrorKind::parse, std::string("vocabulary: missing or invalid '") + name + "'");
        using T = std::decay_t<decltype(out)>;
        const uint64_t x = j[name].get<uint64_t>();
        if (x > std::numeric_limits<T>::max())
            throw Error(ErrorKind::parse, std::string("vocabulary: '") + name + "' is out of range");
        out = static_cast<T>(x);
    };
    if (j.is_object() && j.contains("scheme")) {
        if (!j["scheme"].is_string()) throw Error(ErrorKind::parse, "vocabulary: 'scheme' is not a string");
        const std::string name = j["scheme"].get<std::string>();
        if (name == "vertexregen") v.scheme = Scheme::vertexregen;
        else if (name == "compact" && !j.contains("layout")) v.scheme = Scheme::compact_v1;  // 0.3.0's
        else if (name == "compact") {
            const uint64_t layout = j["layout"].is_number_unsigned() ? j["layout"].get<uint64_t>() : 0;
            if (layout == 3) v.scheme = Scheme::compact;
            else if (layout == 2) v.scheme = Scheme::compact_v2;  // 1.0.0's
            else
                throw Error(ErrorKind::parse, "vocabulary: compact layout version " + j["layout"].dump() +
                                                  " is not one this pmtok reads (1, 0.3.0's, written without "
                                                  "'layout'; 2, 1.0.0's; and 3)");
        } else if (name == "compact-v1")
            v.scheme = Scheme::compact_v1;
        else if (name == "compact-v2")
            v.scheme = Scheme::compact_v2;
        else
            throw Error(ErrorKind::parse,
                        "vocabulary: unknown token scheme '" + name + "' (this pmtok reads vertexregen and compact)");
    }
    field("bins", v.bins);
    field("pad", v.pad), field("bos", v.bos), field("eos", v.eos), field("sep", v.sep), field("nil", v.nil);
    field("coord_offset", v.coord_offset);
    if (is_compact(v.scheme)) {
        field("digit_base", v.digit_base), field("low_offset", v.low_offset), field("high_offset", v.high_offset);
        field("delta_radius", v.delta_radius), field("delta_offset", v.delta_offset);
        field("coarse_radius", v.coarse_radius), field("coarse_offset", v.coarse_offset);
    }
    if (v.joint_count()) {  // derived from the others; a file that says otherwise is not this layout
        uint32_t skips = 0, pairs = 0;
        Token offset = 0;
        field("joint_skips", skips), field("joint_pairs", pairs), field("joint_offset", offset);
        if (skips != v.joint_skips() || pairs != v.joint_pairs() || offset != v.joint_offset())
            throw Error(ErrorKind::parse, "vocabulary: joint tokens other than layout 3's (" +
                                              std::to_string(v.joint_skips()) + " x " + std::to_string(v.joint_pairs()) +
                                              " from id " + std::to_string(v.joint_offset()) + ")");
    }
    try {
        v.validate();
    } catch (const Error& e) {
        throw Error(ErrorKind::parse, e.what());
    }
    return v;
}

bool Vocabulary::operator==(const Vocabulary& o) const {
    return scheme == o.scheme && digit_base == o.digit_base && low_offset == o.low_offset &&
           high_offset == o.high_offset && delta_radius == o.delta_radius && delta_offset == o.delta_offset &&
           coarse_radius == o.coarse_radius && coarse_offset == o.coarse_offset && bins == o.bins && pad == o.pad &&
           bos == o.bos && eos == o.eos && sep == o.sep && nil == o.nil && coord_offset == o.coord_offset;
}

}  // namespace pmtok
