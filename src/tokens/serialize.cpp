#include <nlohmann/json.hpp>

#include <algorithm>
#include <numeric>

#include "pmtok/error.hpp"
#include "pmtok/tokens.hpp"
#include "tokens/base_tokens.hpp"
#include "tokens/compact_layout.hpp"
#include "tokens/compact_order.hpp"
#include "util/huge_pages.hpp"

namespace pmtok {

QuantizedMesh canonical_base(const QuantizedMesh& base) {
    const size_t n = base.positions.size();
    std::vector<uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    auto yxz = [&](uint32_t v) {
        const GridPoint& p = base.positions[v];
        return std::array<uint16_t, 3>{p[1], p[0], p[2]};
    };
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return yxz(a) < yxz(b); });
    std::vector<uint32_t> rank(n);
    QuantizedMesh out;
    out.bins = base.bins;
    out.positions.resize(n);
    for (uint32_t i = 0; i < n; ++i) {
        rank[order[i]] = i;
        out.positions[i] = base.positions[order[i]];
    }
    out.faces.reserve(base.faces.size());
    for (const Triangle& f : base.faces) {
        Triangle g{rank[f[0]], rank[f[1]], rank[f[2]]};
        std::rotate(g.begin(), std::min_element(g.begin(), g.end()), g.end());  // keeps orientation
        out.faces.push_back(g);
    }
    std::sort(out.faces.begin(), out.faces.end());
    return out;
}

namespace {

constexpr size_t kFrameTokens = 3;  // <bos> <sep> <eos>
size_t split_tokens(const VSplit& v) { return v.is_boundary() ? 10 : 12; }

// How many splits fit, and the totals, for a token budget (0 = unlimited).
SequenceStats plan(const ProgressiveMesh& pm, size_t max_tokens) {
    SequenceStats st;
    st.base_faces = pm.base.faces.size();
    st.faces = st.base_faces;
    for (const VSplit& v : pm.splits) st.faces += v.faces_added();
    size_t tokens = kFrameTokens + 9 * st.base_faces;
    if (max_tokens && tokens > max_tokens)
        throw Error(ErrorKind::too_long, "the base mesh needs " + std::to_string(tokens) +
                                             " tokens, more than max_tokens = " + std::to_string(max_tokens));
    for (const VSplit& v : pm.splits) {
        if (max_tokens && tokens + split_tokens(v) > max_tokens) break;
        tokens += split_tokens(v);
        ++st.vsplits;
        st.boundary_vsplits += v.is_boundary();
    }
    st.dropped_vsplits = pm.splits.size() - st.vsplits;
    st.tokens = tokens;
    return st;
}

}  // namespace

std::vector<Field> fields(const SequenceStats& s) {
    auto count = [](const char* name, size_t n) { return Field{name, double(n), true}; };
    std::vector<Field> out = {count("faces", s.faces),
                              count("base_faces", s.base_faces),
                              count("vsplits", s.vsplits),
                              count("boundary_vsplits", s.boundary_vsplits),
                              count("dropped_vsplits", s.dropped_vsplits),
                              count("tokens", s.tokens),
                              Field{"meshxl_ratio", s.meshxl_ratio(), false},
                              count("without_halfedge_tokens", s.without_halfedge_tokens()),
                              count("vocabulary_size", s.vocabulary_size),
                              Field{"log2_vocabulary", s.log2_vocabulary(), false},
                              Field{"tokens_per_face", s.tokens_per_face(), false},
                              Field{"bits_per_face", s.bits_per_face(), false},
                              Field{"entropy_bits_per_face", s.entropy_bits_per_face(), false}};
    if (is_compact(s.scheme)) out.push_back(count("escapes", s.escapes));
    return out;
}

std::string SequenceStats::to_json() const {
    nlohmann::ordered_json j;
    for (const Field& f : fields(*this)) {
        if (f.integer) j[f.name] = uint64_t(f.value);
        else j[f.name] = f.value;
    }
    return j.dump();
}

SequenceStats sequence_stats(const ProgressiveMesh& pm, size_t max_tokens) {
    return sequence_stats(pm, Scheme::vertexregen, max_tokens);
}

void check_bins(const ProgressiveMesh& pm, const Vocabulary& vocab) {
    if (pm.base.bins != vocab.bins)
        throw Error(ErrorKind::invalid_argument, "the mesh has " + std::to_string(pm.base.bins) +
                                                     " bins, the vocabulary " + std::to_string(vocab.bins));
}

void append_point(std::vector<Token>& out, const Vocabulary& vocab, const GridPoint& p) {
    for (uint16_t c : p) {
        if (c >= vocab.bins)  // its id would be another token's, or none
            throw Error(ErrorKind::invalid_argument, "coordinate " + std::to_string(c) + " is outside the grid of " +
                                                         std::to_string(vocab.bins) + " bins");
        out.push_back(vocab.coord(c));
    }
}

void append_base(std::vector<Token>& out, const Vocabulary& vocab, const QuantizedMesh& canonical) {
    out.push_back(vocab.bos);
    for (const Triangle& f : canonical.faces)
        for (uint32_t v : f) append_point(out, vocab, canonical.positions[v]);
    out.push_back(vocab.sep);
}

SequenceStats sequence_stats(const ProgressiveMesh& pm, Scheme scheme, size_t max_tokens) {
    SequenceStats st;
    serialize(pm, Vocabulary::for_scheme(scheme, pm.base.bins), max_tokens, &st);
    return st;
}

std::vector<Token> serialize(const ProgressiveMesh& pm, const Vocabulary& vocab, size_t max_tokens,
                             SequenceStats* stats) {
    check_bins(pm, vocab);
    if (is_compact(vocab.scheme)) {
        std::vector<Token> out = serialize_compact(pm, vocab, max_tokens, stats);
        if (stats) measure_tokens(*stats, out, vocab);
        return out;
    }
    SequenceStats st = plan(pm, max_tokens);
    std::vector<Token> out;
    reserve_huge(out, st.tokens);
    append_base(out, vocab, canonical_base(pm.base));
    for (size_t i = 0; i < st.vsplits; ++i) {
        const VSplit& v = pm.splits[i];
        append_point(out, vocab, v.s);
        v.has_l ? append_point(out, vocab, v.l) : out.push_back(vocab.nil);
        v.has_r ? append_point(out, vocab, v.r) : out.push_back(vocab.nil);
        append_point(out, vocab, v.t);
    }
    out.push_back(vocab.eos);
    if (stats) {
        measure_tokens(st, out, vocab);
        *stats = st;
    }
    return out;
}

namespace {

// Where M0 ends in a whole sequence: the index just after <sep>. Throws as truncate_tokens does.
size_t base_extent(const std::vector<Token>& tokens, const Vocabulary& vocab, size_t max_tokens) {
    auto bad = [](const std::string& what) { throw Error(ErrorKind::invalid_sequence, what); };
    const size_t n = tokens.size();
    if (n == 0 || tokens[0] != vocab.bos) bad("the sequence does not start with <bos>");
    size_t i = 1;
    while (i < n && vocab.is_coord(tokens[i])) ++i;
    if (i == n || tokens[i] != vocab.sep || (i - 1) % 9 != 0 || i == 1)
        bad("token " + std::to_string(i) + ": expected M0 (9 coordinates per face) and <sep>");
    ++i;  // just after <sep>
    if (i + 1 > max_tokens)
        throw Error(ErrorKind::too_long, "M0 needs " + std::to_string(i + 1) + " tokens with <eos>, more than " +
                                             std::to_string(max_tokens));
    return i;
}

// Where the vsplit starting at tokens[i] ends; throws Error(invalid_sequence) when none does.
size_t split_end_or_throw(const std::vector<Token>& tokens, size_t i, const Vocabulary& vocab) {
    auto bad = [](const std::string& what) { throw Error(ErrorKind::invalid_sequence, what); };
    const size_t n = tokens.size();
    if (is_compact(vocab.scheme)) {
        const size_t end = compact::split_end(tokens, i, vocab);
        if (end == 0) bad("token " + std::to_string(i) + ": expected a compact vsplit (s, lr, t)");
        return end;
    }
    auto point = [&] {
        for (int k = 0; k < 3; ++k, ++i)
            if (i >= n || !vocab.is_coord(tokens[i])) bad("token " + std::to_string(i) + ": expected a coordinate");
    };
    auto neighbour = [&] {
        if (i < n && tokens[i] == vocab.nil) ++i;
        else point();
    };
    point(), neighbour(), neighbour(), point();
    return i;
}

}  // namespace

std::vector<Token> truncate_tokens(const std::vector<Token>& tokens, const Vocabulary& vocab, size_t max_tokens) {
    auto bad = [](const std::string& what) { throw Error(ErrorKind::invalid_sequence, what); };
    const size_t n = tokens.size();
    size_t i = base_extent(tokens, vocab, max_tokens), boundary = i;
    while (i < n && tokens[i] != vocab.eos) {
        i = split_end_or_throw(tokens, i, vocab);
        if (i + 1 > max_tokens) break;  // this vsplit and <eos> do not fit
        boundary = i;
    }
    if (i < n && tokens[i] == vocab.eos && i + 1 != n) bad("tokens after <eos>");
    if (i >= n) bad("the sequence has no <eos>");
    std::vector<Token> out(tokens.begin(), tokens.begin() + long(boundary));
    out.push_back(vocab.eos);
    return out;
}

ProgressiveMesh in_sequence_order(const ProgressiveMesh& pm, Scheme scheme) {
    if (compact_layout_of(scheme) < 2) return pm;  // layouts 2 and 3 write the batched order
    ProgressiveMesh out;
    out.base = pm.base;
    const compact::Order order = compact::batch_order(pm, compact::kBatchWindowDivisor);
    out.splits.reserve(order.splits.size());
    for (size_t i : order.splits) out.splits.push_back(pm.splits[i]);
    return out;
}

std::vector<size_t> level_token_counts(const ProgressiveMesh& pm, Scheme scheme) {
    const Vocabulary vocab = Vocabulary::for_scheme(scheme, pm.base.bins);
    const std::vector<Token> tokens = serialize(pm, vocab);
    std::vector<size_t> counts;
    counts.reserve(pm.splits.size() + 1);
    size_t i = base_extent(tokens, vocab, tokens.size());
    counts.push_back(i + 1);  // + <eos>
    while (tokens[i] != vocab.eos) {
        i = split_end_or_throw(tokens, i, vocab);
        counts.push_back(i + 1);
    }
    return counts;
}

}  // namespace pmtok
