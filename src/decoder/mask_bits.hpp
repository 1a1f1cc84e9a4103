// Setting and clearing token bits of a mask (bit t of word t / 64), single or by the word.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pmtok/tokens.hpp"

namespace pmtok {

inline void allow(uint64_t* mask, Token t) { mask[t >> 6] |= uint64_t(1) << (t & 63); }
inline void forbid(uint64_t* mask, Token t) { mask[t >> 6] &= ~(uint64_t(1) << (t & 63)); }
// Bits [lo, hi), a word at a time.
inline void allow_range(uint64_t* mask, size_t lo, size_t hi) {
    for (; lo < hi && (lo & 63); ++lo) mask[lo >> 6] |= uint64_t(1) << (lo & 63);
    for (; lo + 64 <= hi; lo += 64) mask[lo >> 6] = ~uint64_t(0);
    for (; lo < hi; ++lo) mask[lo >> 6] |= uint64_t(1) << (lo & 63);
}
inline void allow_coords(uint64_t* mask, const Vocabulary& vocab) {
    allow_range(mask, vocab.coord_offset, size_t(vocab.coord_offset) + vocab.bins);
}

}  // namespace pmtok
