// Helpers shared by the token tests of both schemes: a generated mesh's progressive mesh, a mask's
// bits, a decoder fed a prefix, and the check that the mask holds exactly the tokens feed() accepts.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "pmtok/decoder.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/progressive.hpp"

namespace pmtok::testing {

// `m` prepared on a grid of `bins` (it must be accepted) and simplified.
inline ProgressiveMesh encode_generated(const Mesh& m, uint32_t bins = 128) {
    const Prepared p = prepare(m, {bins});
    EXPECT_TRUE(p.accepted()) << p.detail;
    return simplify(p.mesh);
}

inline bool bit(const std::vector<uint64_t>& mask, Token t) { return (mask[t >> 6] >> (t & 63)) & 1; }

inline Decoder fed(const std::vector<Token>& prefix, const Vocabulary& vocab = Vocabulary{},
                   const DecoderOptions& options = {}) {
    Decoder d(vocab, options);
    for (Token t : prefix) EXPECT_TRUE(d.feed(t).ok());
    return d;
}

// The mask holds exactly the tokens the decoder accepts now; with with_feed, checked against a real
// feed of a fresh decoder too (made with `options`, those `d` was made with).
inline void expect_mask_exact(const Decoder& d, const std::vector<Token>& prefix, bool with_feed,
                              const DecoderOptions& options = {}) {
    const std::vector<uint64_t> mask = d.allowed();
    const Vocabulary& vocab = d.vocabulary();
    for (size_t t = 0; t < vocab.size() + 3; ++t) {  // a few ids past the vocabulary too
        const bool in_mask = t < vocab.size() && bit(mask, Token(t));
        ASSERT_EQ(d.accepts(Token(t)), in_mask) << "token " << t << " after " << prefix.size() << " tokens";
        if (with_feed) {
            Decoder probe = fed(prefix, vocab, options);
            ASSERT_EQ(probe.feed(Token(t)).ok(), in_mask) << "feed of token " << t << " after " << prefix.size();
        }
    }
}

// Along a real sequence the mask is exact before every token and after the last; every
// `feed_every`-th prefix is checked against feed() too.
inline void expect_mask_exact_along(const std::vector<Token>& tokens, const Vocabulary& vocab, size_t feed_every) {
    Decoder d(vocab);
    std::vector<Token> prefix;
    for (size_t i = 0; i <= tokens.size(); ++i) {
        ASSERT_NO_FATAL_FAILURE(expect_mask_exact(d, prefix, i % feed_every == 0)) << "prefix of " << i;
        if (i == tokens.size()) break;
        ASSERT_TRUE(d.feed(tokens[i]).ok()) << "token " << i;
        prefix.push_back(tokens[i]);
    }
}

}  // namespace pmtok::testing
