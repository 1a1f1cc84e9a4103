// The pieces of the compact scheme's layout that the serializer and the decoder must agree on
// (docs/format.md, "The compact scheme"): numbers as digit tokens, the (l, r) pair as one number,
// offsets from an anchor as one token, and the canonical order of a vertex's ring.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pmtok/tokens.hpp"
#include "progressive/replay.hpp"

namespace pmtok::compact {

using GridOffset = std::array<int32_t, 3>;

// Layouts 2 and 3 (compact-v2, compact) write s as its skip: the vertices passed over going up from the
// previous s, wrapping past the last vertex (the first s is its vertex number); compact-v1 writes s
// as its vertex number. The skips are short when the splits come in batches ascending by s: the
// pipeline puts them so (in_sequence_order, compact::batch_order with this window divisor: a batch
// looks an eighth of the current vertex count ahead in the engine's order).
constexpr uint32_t kBatchWindowDivisor = 8;
inline bool writes_skips(const Vocabulary& vocab) { return compact_layout_of(vocab.scheme) >= 2; }
constexpr uint32_t kNoPrevious = 0xffffffffu;
// The skip from `previous` (kNoPrevious before the first split) to s among n vertices, and back.
inline uint64_t skip_of(uint32_t previous, uint32_t s, uint64_t n) {
    return previous == kNoPrevious ? s : (uint64_t(s) + n - previous - 1) % n;
}
inline uint32_t vertex_of_skip(uint32_t previous, uint64_t skip, uint64_t n) {
    return uint32_t(previous == kNoPrevious ? skip : (previous + 1 + skip) % n);
}

// Appends `value` in base vocab.digit_base: high digit tokens, then one low digit token.
void append_number(std::vector<Token>& out, const Vocabulary& vocab, uint64_t value);

// s's neighbours in rotation order from the canonical start: the first border neighbour of a
// border vertex (ReplayMesh::ring's start), the lowest vertex number of an interior one.
void canonical_ring(const ReplayMesh& mesh, uint32_t s, std::vector<uint32_t>& ring, bool& boundary);

// The (l, r) pair as one number. The places of a ring of `ring_size` are 0 .. ring_size - 1, and
// for a border vertex place ring_size stands for <nil> (the gap), so there are m = ring_size
// (+ 1 at a border) places; l at place a and r at place b != a is a * (m - 1) + (b - a - 1 mod m),
// and every number below m * (m - 1) is a valid pair.
uint64_t pair_count(size_t ring_size, bool boundary);
uint64_t pair_number(size_t ring_size, bool boundary, size_t l_place, size_t r_place);
void pair_places(size_t ring_size, bool boundary, uint64_t number, size_t& l_place, size_t& r_place);
// Layout 3 numbers the same pairs by how evenly they split the ring, so that the pairs a split
// usually has (l and r across s from each other) get the small numbers the joint tokens hold. The
// gap g = (b - a - 1) mod m (places strictly between l and r going forward, 0 .. m - 2) has rank 0
// when it is nearest (m - 2) / 2, then alternately one more and one less (the larger first on a tie):
// the number is rank(g) * m + a. The other layouts number by ring order (above).
uint64_t even_pair_number(size_t ring_size, bool boundary, size_t l_place, size_t r_place);
void even_pair_places(size_t ring_size, bool boundary, uint64_t number, size_t& l_place, size_t& r_place);
inline bool numbers_pairs_by_evenness(const Vocabulary& vocab) { return vocab.scheme == Scheme::compact; }
inline uint64_t pair_number(const Vocabulary& vocab, size_t ring_size, bool boundary, size_t l_place, size_t r_place) {
    return numbers_pairs_by_evenness(vocab) ? even_pair_number(ring_size, boundary, l_place, r_place)
                                            : pair_number(ring_size, boundary, l_place, r_place);
}
inline void pair_places(const Vocabulary& vocab, size_t ring_size, bool boundary, uint64_t number, size_t& l_place,
                        size_t& r_place) {
    if (numbers_pairs_by_evenness(vocab)) return even_pair_places(ring_size, boundary, number, l_place, r_place);
    pair_places(ring_size, boundary, number, l_place, r_place);
}

// Layout 3: whether (skip, pair) is written as one joint token, and that token. Otherwise the skip
// and then the pair are digit numbers, and a pair after a skip below joint_skips is at least
// joint_pairs (one spelling per split).
inline bool is_joint_pair(const Vocabulary& vocab, uint64_t skip, uint64_t pair) {
    return skip < vocab.joint_skips() && pair < vocab.joint_pairs();
}
inline Token joint_token(const Vocabulary& vocab, uint64_t skip, uint64_t pair) {
    return Token(vocab.joint_offset() + skip * vocab.joint_pairs() + pair);
}

// The cell t is written relative to: the midpoint of l and r (rounded up) when both exist, else s.
GridPoint anchor(const GridPoint& s, const GridPoint* l, const GridPoint* r);
// The offset t - anchor of delta token index i, and the index of an offset (-1 when a component is
// beyond the radius).
GridOffset delta_offset(const Vocabulary& vocab, uint32_t index);
int64_t delta_index(const Vocabulary& vocab, const GridOffset& d);

// Beyond the offsets: d = side * c + f, f in [-R, R]^3 (side = 2R + 1). The block c of an offset
// (c = 0 when d has an offset token), the index of a block's token (-1 for 0 or beyond the coarse
// radius), and the block of a coarse token index.
GridOffset coarse_block(const Vocabulary& vocab, const GridOffset& d);
int64_t coarse_index(const Vocabulary& vocab, const GridOffset& c);
GridOffset coarse_of(const Vocabulary& vocab, uint32_t index);

// Where the vsplit starting at tokens[i] ends, from the token layout alone (decode() checks it
// against the mesh); 0 when the tokens there are not a whole vsplit.
size_t split_end(const std::vector<Token>& tokens, size_t i, const Vocabulary& vocab);

}  // namespace pmtok::compact
