// A finished sequence names its scheme by token 0 (scheme_of, vocabulary_of), and decode() under a
// token budget accepts exactly what feed() accepts, on every prefix, for both schemes.
#include <gtest/gtest.h>

#include <string>

#include "generators.hpp"
#include "pmtok/decoder.hpp"
#include "pmtok/error.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/token_file.hpp"

using namespace pmtok;

namespace {

ProgressiveMesh simplified(const Mesh& m, uint32_t bins) {
    const Prepared p = prepare(m, {bins});
    EXPECT_TRUE(p.accepted()) << p.detail;
    return simplify(p.mesh);
}

// What feeding `tokens` one by one to a Decoder with `options` says: "" when every token is accepted
// and the sequence is finished, else decode()'s message for the first refusal (or the missing <eos>).
std::string fed_verdict(const std::vector<Token>& tokens, const Vocabulary& vocab, DecoderOptions options) {
    Decoder d(vocab, options);
    for (size_t i = 0; i < tokens.size(); ++i) {
        const FeedResult r = d.feed(tokens[i]);
        if (!r.ok())
            return "token " + std::to_string(i) + " (id " + std::to_string(tokens[i]) + "): " + to_string(r.error);
    }
    if (d.phase() != Decoder::Phase::done)
        return "the sequence ends after " + std::to_string(tokens.size()) + " tokens without <eos>";
    return "";
}

std::string decode_verdict(const std::vector<Token>& tokens, const Vocabulary& vocab, DecoderOptions options) {
    try {
        decode(tokens, vocab, options);
        return "";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::invalid_sequence);
        return e.what();
    }
}

}  // namespace

TEST(SequenceScheme, TokenZeroNamesTheScheme) {
    const ProgressiveMesh pm = simplified(gen::icosphere(1), 32);
    for (Scheme s : all_schemes()) {
        const Vocabulary v = Vocabulary::for_scheme(s, 32);
        const std::vector<Token> tokens = serialize(pm, v);
        ASSERT_EQ(scheme_of(tokens), s);
        EXPECT_EQ(vocabulary_of(tokens, 32), v);
        EXPECT_EQ(vocabulary_of(tokens, 32, s), v);
        // <bos> is the same id whatever bins is.
        EXPECT_EQ(Vocabulary::for_scheme(s, 2).bos, v.bos);
        EXPECT_EQ(Vocabulary::for_scheme(s, 4096).bos, v.bos);
    }
    EXPECT_EQ(scheme_of({1}), Scheme::vertexregen);
    EXPECT_EQ(scheme_of({7}), Scheme::compact);
    EXPECT_EQ(scheme_of({6}), Scheme::compact_v2);  // 1.0.0's compact layout
    EXPECT_EQ(scheme_of({5}), Scheme::compact_v1);  // 0.3.0's compact layout
    EXPECT_EQ(scheme_of({}), std::nullopt);
    EXPECT_EQ(scheme_of({0, 1}), std::nullopt);
    EXPECT_EQ(scheme_of({8}), std::nullopt);
    // Token 0 of no scheme: vertexregen's vocabulary, so the decoder names expected_bos at token 0.
    EXPECT_EQ(vocabulary_of({8, 2}, 32), Vocabulary::reference(32));
    EXPECT_EQ(vocabulary_of({8, 2}, 32, Scheme::compact), Vocabulary::compact(32));
}

TEST(SequenceScheme, AGivenSchemeThatDisagreesWithTokenZeroIsAnErrorNamingBoth) {
    const std::vector<Token> compact = serialize(simplified(gen::icosphere(1), 32), Vocabulary::compact(32));
    try {
        vocabulary_of(compact, 32, Scheme::vertexregen);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::invalid_argument);
        const std::string what = e.what();
        EXPECT_NE(what.find("compact"), std::string::npos) << what;
        EXPECT_NE(what.find("vertexregen"), std::string::npos) << what;
    }
    const std::vector<Token> regen = serialize(simplified(gen::icosphere(1), 32), Vocabulary::reference(32));
    EXPECT_THROW(vocabulary_of(regen, 32, Scheme::compact), Error);
}

TEST(SequenceScheme, BareTokenFilesAreReadInTheSchemeTokenZeroNames) {
    const ProgressiveMesh pm = simplified(gen::torus(8, 5), 64);
    for (Scheme s : all_schemes()) {
        TokenFile f;
        f.vocab = Vocabulary::for_scheme(s, 64);
        f.tokens = serialize(pm, f.vocab);
        for (TokenFormat fmt : {TokenFormat::txt, TokenFormat::npy}) {
            const TokenFile back = parse_token_file(format_token_file(f, fmt), "x", 64);
            EXPECT_EQ(back.vocab, f.vocab) << to_string(s) << " " << to_string(fmt);
            EXPECT_EQ(back.tokens, f.tokens);
        }
    }
}

// decode(tokens, options) and feeding the same tokens to Decoder(options) agree on every candidate:
// each prefix of a real sequence closed with <eos> (most close a vsplit midway; those at a vsplit
// boundary are coarser levels that a budget may or may not allow), under budgets around the
// lengths involved. The bulk split path must apply the budget exactly as feed() does.
TEST(SequenceScheme, DecodeUnderABudgetAgreesWithFeedOnEveryPrefix) {
    size_t accepted = 0, over_budget = 0, checked = 0;
    for (const Mesh& m : {gen::icosphere(1), gen::grid(4), gen::open_fan(9)}) {
        const ProgressiveMesh pm = simplified(m, 32);
        for (Scheme s : all_schemes()) {
            const Vocabulary vocab = Vocabulary::for_scheme(s, 32);
            const std::vector<Token> full = serialize(pm, vocab);
            const size_t n = full.size();
            for (size_t budget : {size_t(0), n, n + 1, n + 2, n - 1, n - 3, n - 8, n / 2, n / 3, size_t(12)}) {
                DecoderOptions options;
                options.max_tokens = budget;
                for (size_t k = 1; k < n; ++k) {
                    std::vector<Token> candidate(full.begin(), full.begin() + long(k));
                    candidate.push_back(vocab.eos);
                    const std::string fed = fed_verdict(candidate, vocab, options);
                    ASSERT_EQ(decode_verdict(candidate, vocab, options), fed)
                        << to_string(s) << " budget " << budget << " prefix " << k;
                    ++checked;
                    accepted += fed.empty();
                    over_budget += fed.find("over_budget") != std::string::npos;
                    if (fed.empty() && budget > 0) {
                        // decode_level and decode_max_faces read under the same budget.
                        EXPECT_NO_THROW(decode_level(candidate, vocab, k, options));
                        EXPECT_NO_THROW(decode_max_faces(candidate, vocab, k, options));
                    }
                }
            }
        }
    }
    // The candidates exercise both outcomes, and the budget's refusals among the failures.
    EXPECT_GT(accepted, 100u);
    EXPECT_GT(over_budget, 100u);
    EXPECT_GT(checked, 10000u);
}
