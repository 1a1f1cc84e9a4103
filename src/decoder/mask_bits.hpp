// Setting and clearing token bits of a mask (bit t of word t / 64), single or by the word.
#pragma once

#include <cstddef>
#include <cstdint>

#include "pmtok/tokens.hpp"

namespace pmtok {

inline void allow(uint64_t* mask, Token t) { mask[t >> 6] |= uint64_t(1) << (t & 63); }
inline void forbid(uint64_t* mask, Token t) { mask[t >> 6] &= ~(uint64_t(1) << (t & 63)); }
// Bits [lo, hi), a word at a time, the partial first and last words included.
inline void allow_range(uint64_t* mask, size_t lo, size_t hi) {
    if (lo >= hi) return;
    size_t w = lo >> 6;
    const size_t last = (hi - 1) >> 6;
    const uint64_t head = ~uint64_t(0) << (lo & 63), tail = ~uint64_t(0) >> (63 - ((hi - 1) & 63));
    if (w == last) {
        mask[w] |= head & tail;
        return;
    }
    mask[w++] |= head;
    for (; w < last; ++w) mask[w] = ~uint64_t(0);
    mask[last] |= tail;
}
inline void allow_coords(uint64_t* mask, const Vocabulary& vocab) {
    allow_range(mask, vocab.coord_offset, size_t(vocab.coord_offset) + vocab.bins);
}

}  // namespace pmtok
