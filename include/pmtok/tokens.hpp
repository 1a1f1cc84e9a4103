// Token sequences, in one of two schemes (docs/format.md), both
//   <bos> M0 <sep> vsplit_0 ... vsplit_{n-1} <eos>
// M0 is MeshXL style: 9 coordinate tokens per face (x, y, z of each corner) in canonical order.
// vertexregen (the default, the paper's layout): a vsplit is s l r t, 3 coordinates each, with
// <nil> (one token) for a missing l or r.
// compact (layout 3): the splits in batches of independent splits; s is a skip from the previous s,
// l and r together one number (their places in s's ring, the most even split of the ring first); a
// short skip and a small pair are one joint token, else each is digit tokens; t is one offset token
// from a point s, l and r give, or, when farther, a block and an offset or 3 coordinates.
// compact-v2: 1.0.0's compact layout (layout 2: no joint tokens, pairs in ring order), still written.
// compact-v1: 0.3.0's compact layout (the engine's order, s as a vertex number), still written.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pmtok/progressive.hpp"

namespace pmtok {

using Token = uint16_t;

enum class Scheme { vertexregen, compact, compact_v1, compact_v2 };
// The compact layouts share their token kinds (digits, offsets, blocks) and decoder.
inline bool is_compact(Scheme scheme) { return scheme != Scheme::vertexregen; }
// The layout number a compact scheme's files record: compact 3, compact-v2 2, compact-v1 1 (written
// without one, as 0.3.0 did); 0 for vertexregen.
uint32_t compact_layout_of(Scheme scheme);
const char* to_string(Scheme scheme);
// "vertexregen", "compact", "compact-v1" or "compact-v2"; throws pmtok::Error(invalid_argument) otherwise.
Scheme scheme_from_string(const std::string& name);

// Token ids. The reference layout (default): <pad> 0, <bos> 1, <eos> 2, <sep> 3, <nil> 4, and grid
// value q is token q + 5; size bins + 5.
// The compact schemes keep <pad> <eos> <sep> <nil> at 0, 2, 3, 4, never use id 1 (vertexregen's
// <bos>) and have their own <bos>: 5 for compact-v1, 6 for compact-v2, 7 for compact (each never
// uses the older layouts' <bos>), so the first token of any file names its scheme and layout; then the coordinates, the digits and the offsets
// (see the compact_* members).
struct Vocabulary {
    Scheme scheme = Scheme::vertexregen;
    uint32_t bins = 128;
    Token pad = 0, bos = 1, eos = 2, sep = 3, nil = 4;
    Token coord_offset = 5;  // grid value q is token coord_offset + q
    // compact only: a number is written in base digit_base, most significant digit first, every
    // digit but the last as a "high" token (high_offset + d), the last as a "low" one (low_offset + d).
    uint32_t digit_base = 0;
    Token low_offset = 0, high_offset = 0;
    // compact only: t - anchor in [-delta_radius, delta_radius]^3 is one token from delta_offset.
    uint32_t delta_radius = 0;
    Token delta_offset = 0;
    // compact only: beyond the offsets, t - anchor = side * c + f with side = 2 * delta_radius + 1,
    // c in [-coarse_radius, coarse_radius]^3 (not 0) one token from coarse_offset, then f an offset token.
    uint32_t coarse_radius = 0;
    Token coarse_offset = 0;

    static Vocabulary reference(uint32_t bins);
    // MeshXL's layout: coordinates first (q is token q), then <pad> <bos> <eos> <sep> <nil>.
    static Vocabulary coordinates_first(uint32_t bins);
    // The compact scheme's layout for `bins`.
    static Vocabulary compact(uint32_t bins);
    // 1.0.0's compact layout 2 (scheme compact-v2): no joint tokens, <bos> 6 and every id one lower.
    static Vocabulary compact_v2(uint32_t bins);
    // 0.3.0's compact layout (scheme compact-v1): layout 2's token kinds, <bos> 5 and every id two lower.
    static Vocabulary compact_v1(uint32_t bins);
    // reference(bins), compact(bins), compact_v1(bins) or compact_v2(bins).
    static Vocabulary for_scheme(Scheme scheme, uint32_t bins);

    size_t size() const;  // highest id + 1
    bool is_coord(Token t) const { return t >= coord_offset && uint32_t(t - coord_offset) < bins; }
    uint16_t value(Token t) const { return uint16_t(t - coord_offset); }  // precondition: is_coord(t)
    Token coord(uint16_t q) const { return Token(coord_offset + q); }
    // compact only.
    uint32_t delta_count() const { return (2 * delta_radius + 1) * (2 * delta_radius + 1) * (2 * delta_radius + 1); }
    bool is_low(Token t) const { return t >= low_offset && uint32_t(t - low_offset) < digit_base; }
    bool is_high(Token t) const { return t >= high_offset && uint32_t(t - high_offset) < digit_base; }
    bool is_delta(Token t) const { return t >= delta_offset && uint32_t(t - delta_offset) < delta_count(); }
    uint32_t coarse_count() const {
        return (2 * coarse_radius + 1) * (2 * coarse_radius + 1) * (2 * coarse_radius + 1) - 1;
    }
    bool is_coarse(Token t) const { return t >= coarse_offset && uint32_t(t - coarse_offset) < coarse_count(); }
    // compact (layout 3) only: a skip below joint_skips() and a pair number below joint_pairs() are
    // one token, joint_offset() + skip * joint_pairs() + pair, after the blocks (0 joint tokens in the
    // other layouts). Derived from the scheme, so the struct keeps 1.0's members (and ABI).
    uint32_t joint_skips() const { return scheme == Scheme::compact ? 32 : 0; }
    uint32_t joint_pairs() const { return scheme == Scheme::compact ? 32 : 0; }
    Token joint_offset() const { return Token(coarse_offset + coarse_count()); }
    uint32_t joint_count() const { return joint_skips() * joint_pairs(); }
    bool is_joint(Token t) const { return t >= joint_offset() && uint32_t(t - joint_offset()) < joint_count(); }
    // Throws pmtok::Error(invalid_argument) when ids collide or exceed 16 bits, or bins is out of range.
    void validate() const;

    std::string to_json() const;
    // Throws pmtok::Error(parse) on malformed JSON or missing fields, or a scheme this pmtok does not
    // know; without a "scheme" field (files before it) the scheme is vertexregen. "compact" with
    // "layout": 3 is the compact scheme, with "layout": 2 (1.0.0's files) compact-v2, without
    // "layout" (0.3.0's files) compact-v1; any other layout is refused with its number.
    static Vocabulary from_json(const std::string& json);
    bool operator==(const Vocabulary& o) const;
};

// Every scheme this pmtok reads, in the order of the enum.
const std::vector<Scheme>& all_schemes();

// The scheme a finished sequence names by its first token: each scheme's <bos> (vertexregen 1,
// compact-v1 5, compact-v2 6, compact 7, whatever bins is) is an id that no other scheme's sequence starts with. nullopt for an
// empty sequence or a first token that is no scheme's <bos>. This is the one place the rule lives:
// every call that reads a finished sequence without being told its scheme asks it.
std::optional<Scheme> scheme_of(const std::vector<Token>& tokens);

// The vocabulary to read a finished sequence with: of `given` when set, else of scheme_of(tokens),
// else vertexregen's (the decoder then reports expected_bos at token 0). Throws
// pmtok::Error(invalid_argument) naming both schemes when `given` disagrees with token 0, and as
// Vocabulary::for_scheme does for bins out of range.
Vocabulary vocabulary_of(const std::vector<Token>& tokens, uint32_t bins, std::optional<Scheme> given = std::nullopt);

// MeshXL spends 9 tokens per face (3 coordinates per corner): the yardstick of every compression
// figure pmtok prints. 0 for a mesh without faces.
inline size_t meshxl_tokens(size_t faces) { return 9 * faces; }
inline double meshxl_ratio(size_t tokens, size_t faces) {
    return faces ? double(tokens) / double(meshxl_tokens(faces)) : 0;
}

// The statistics of one sequence; the paper's compression table is built from these.
struct SequenceStats {
    Scheme scheme = Scheme::vertexregen;
    size_t faces = 0;             // faces of the full mesh M
    size_t base_faces = 0;        // faces of M0
    size_t vsplits = 0;           // vsplits in the sequence (after truncation)
    size_t boundary_vsplits = 0;  // of which l or r is <nil>
    size_t dropped_vsplits = 0;   // removed by truncation
    size_t tokens = 0;            // sequence length including <bos>, <sep>, <eos>
    size_t escapes = 0;           // compact: vsplits whose t is written as 3 coordinates
    size_t vocabulary_size = 0;   // Vocabulary::size() of the sequence's scheme and bins
    double entropy_bits = 0;      // unigram_entropy_bits() of the sequence's tokens
    bool truncated() const { return dropped_vsplits > 0; }
    size_t base_tokens() const { return 9 * base_faces; }
    // MeshXL needs 9 tokens per face of M.
    double meshxl_ratio() const { return pmtok::meshxl_ratio(tokens, faces); }
    double tokens_per_face() const { return faces ? double(tokens) / double(faces) : 0; }
    double log2_vocabulary() const { return vocabulary_size ? std::log2(double(vocabulary_size)) : 0; }
    // What the sequence costs written with a fixed-width code: every token log2(vocabulary) bits.
    double bits_per_face() const { return tokens_per_face() * log2_vocabulary(); }
    // The training-free measure (FreeMesh's PTME, per face instead of per coordinate).
    double entropy_bits_per_face() const { return faces ? entropy_bits / double(faces) : 0; }
    double base_share() const { return tokens ? double(base_tokens()) / tokens : 0; }
    double boundary_share() const { return vsplits ? double(boundary_vsplits) / vsplits : 0; }
    // The paper's "without half-edge" variant spends 15 tokens per vsplit, 13 at a boundary.
    size_t without_halfedge_tokens() const {
        return 3 + base_tokens() + 15 * (vsplits - boundary_vsplits) + 13 * boundary_vsplits;
    }
    // {"faces", "base_faces", "vsplits", "boundary_vsplits", "dropped_vsplits", "tokens",
    //  "meshxl_ratio", "without_halfedge_tokens", "vocabulary_size", "log2_vocabulary", "tokens_per_face",
    //  "bits_per_face", "entropy_bits_per_face"}, and for the compact scheme "escapes": the form token
    //  files and the CLI report.
    std::string to_json() const;
};
// The fields of to_json(), in its order.
std::vector<Field> fields(const SequenceStats& stats);

// The information of a sequence under its own unigram distribution: -sum over the distinct ids x of
// c_x log2(c_x / n), c_x the count of x among all n tokens (<bos>, <sep>, <eos> included), i.e. n times
// the empirical entropy in bits per token. 0 for an empty sequence or a single distinct id.
double unigram_entropy_bits(const std::vector<Token>& tokens);
// Sets stats.vocabulary_size and stats.entropy_bits from a sequence and its vocabulary.
void measure_tokens(SequenceStats& stats, const std::vector<Token>& tokens, const Vocabulary& vocab);

// M0 in canonical order (as the reference's sort_quantized_mesh): vertices ascending by (y, x, z),
// faces rotated to start at their smallest index, faces sorted lexicographically.
QuantizedMesh canonical_base(const QuantizedMesh& base);

// Serializes a progressive mesh in vocab.scheme. With max_tokens > 0 the sequence keeps M0 and the longest prefix of
// whole vsplits that fits (including <eos>); throws pmtok::Error(too_long) when M0 alone does not fit.
// Throws pmtok::Error(invalid_argument) when pm.base.bins differs from vocab.bins or a coordinate is
// not below vocab.bins (its token would be another token's id).
std::vector<Token> serialize(const ProgressiveMesh& pm, const Vocabulary& vocab, size_t max_tokens = 0,
                             SequenceStats* stats = nullptr);

// pm with its splits in the order encoding in `scheme` writes them (encode_mesh, datasets): for the
// compact and compact-v2 schemes regrouped into batches of independent splits, each ascending by s's vertex number,
// so that s's skips are short (docs/format.md §4a); the engine's order otherwise. serialize() writes
// the order it is given (in any scheme) and decode() returns the order it reads. Every level is a
// valid mesh and the last is pm's. Throws Error(invalid_argument) when a split does not apply.
ProgressiveMesh in_sequence_order(const ProgressiveMesh& pm, Scheme scheme);

// The longest prefix of a whole sequence that ends at a vsplit boundary and fits max_tokens with
// <eos> appended: again a sequence (a coarser level), for cropping training data. Reads only the
// token layout (decode() checks the meshes). Throws Error(too_long) when M0 alone does not fit, and
// Error(invalid_sequence) when the tokens are not <bos> M0 <sep> vsplits <eos>.
std::vector<Token> truncate_tokens(const std::vector<Token>& tokens, const Vocabulary& vocab, size_t max_tokens);

// For each level k = 0 .. pm.splits.size(), the length of pm's sequence in `scheme` cut after k
// vsplits, <bos> and <eos> included (3 + 9 faces(M0) at level 0). Throws as serialize() does.
std::vector<size_t> level_token_counts(const ProgressiveMesh& pm, Scheme scheme);

// The statistics serialize() reports (it builds the sequence: the entropy needs its tokens; the first
// form is vertexregen).
SequenceStats sequence_stats(const ProgressiveMesh& pm, size_t max_tokens = 0);
SequenceStats sequence_stats(const ProgressiveMesh& pm, Scheme scheme, size_t max_tokens = 0);

}  // namespace pmtok
