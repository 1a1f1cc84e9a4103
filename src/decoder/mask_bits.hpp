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
// Sets the set bits of `bits` (one word) shifted to start at bit `at`.
inline void or_bits(uint64_t* mask, size_t at, uint64_t bits) {
    const size_t w = at >> 6, off = at & 63;
    mask[w] |= bits << off;
    if (off && (bits >> (64 - off))) mask[w + 1] |= bits >> (64 - off);
}
// Sets consecutive bits from `at` on, given a few at a time, a word at a time: bits one by one at
// unaligned places cost more than their reading.
class MaskWriter {
public:
    MaskWriter(uint64_t* mask, size_t at) : mask_(mask), at_(at) {}
    ~MaskWriter() {
        if (filled_) or_bits(mask_, at_, word_);
    }
    MaskWriter(const MaskWriter&) = delete;
    MaskWriter& operator=(const MaskWriter&) = delete;
    // The next `count` bits (at most 64), the low bits of `bits` (those above count zero).
    void push(uint64_t bits, uint32_t count) {
        word_ |= bits << filled_;
        if (filled_ + count < 64) {
            filled_ += count;
            return;
        }
        or_bits(mask_, at_, word_);
        at_ += 64;
        word_ = filled_ ? bits >> (64 - filled_) : 0;
        filled_ = filled_ + count - 64;
    }

private:
    uint64_t* mask_;
    size_t at_;
    uint64_t word_ = 0;    // the bits from at_ on
    uint32_t filled_ = 0;  // how many, below 64
};
inline void allow_coords(uint64_t* mask, const Vocabulary& vocab) {
    allow_range(mask, vocab.coord_offset, size_t(vocab.coord_offset) + vocab.bins);
}

}  // namespace pmtok
