// Decoder helpers shared by the token tests of both schemes: a mask's bits, a decoder fed a
// prefix, and the check that the mask holds exactly the tokens feed() accepts.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "pmtok/decoder.hpp"

namespace pmtok::testing {

inline bool bit(const std::vector<uint64_t>& mask, Token t) { return (mask[t >> 6] >> (t & 63)) & 1; }

inline Decoder fed(const std::vector<Token>& prefix, const Vocabulary& vocab = Vocabulary{}) {
    Decoder d(vocab);
    for (Token t : prefix) EXPECT_TRUE(d.feed(t).ok());
    return d;
}

// The mask holds exactly the tokens the decoder accepts now; with with_feed, checked against a real
// feed of a fresh decoder too.
inline void expect_mask_exact(const Decoder& d, const std::vector<Token>& prefix, bool with_feed) {
    const std::vector<uint64_t> mask = d.allowed();
    const Vocabulary& vocab = d.vocabulary();
    for (size_t t = 0; t < vocab.size() + 3; ++t) {  // a few ids past the vocabulary too
        const bool in_mask = t < vocab.size() && bit(mask, Token(t));
        ASSERT_EQ(d.accepts(Token(t)), in_mask) << "token " << t << " after " << prefix.size() << " tokens";
        if (with_feed) {
            Decoder probe = fed(prefix, vocab);
            ASSERT_EQ(probe.feed(Token(t)).ok(), in_mask) << "feed of token " << t << " after " << prefix.size();
        }
    }
}

}  // namespace pmtok::testing
