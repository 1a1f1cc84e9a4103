// The decoder on arbitrary token streams. Byte 0 picks bins (2..17) and the scheme (its bit 4:
// compact), byte 1 a token budget (none, or 12..); each later byte (two bytes, little-endian, for
// the compact scheme's larger vocabulary) is a token id modulo the vocabulary size (so most are
// valid). Promises checked on every step: accepts() and the mask agree with feed(); while not done,
// the mask is never empty (every accepted prefix can be completed) but in the one dead end
// docs/format.md §5 allows without a budget (an M0 that is not a manifold, at a face boundary, with
// no room for a face); a refused token changes nothing;
// after every completed vsplit the mesh is a valid oriented manifold; with a budget, the sequence
// never outgrows it.
#include <cstdint>
#include <vector>

#include "fuzz_support.hpp"
#include "pmtok/decoder.hpp"
#include "pmtok/prepare.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 2) return 0;
    const uint32_t bins = 2 + data[0] % 16;
    pmtok::DecoderOptions options;
    if (data[1] & 1) options.max_tokens = 12 + data[1] / 2 + data[0];
    const pmtok::Scheme scheme = (data[0] >> 4) & 1 ? pmtok::Scheme::compact : pmtok::Scheme::vertexregen;
    const pmtok::Vocabulary vocab = pmtok::Vocabulary::for_scheme(scheme, bins);
    pmtok::Decoder d(vocab, options);
    std::vector<uint64_t> mask((vocab.size() + 63) / 64);
    const size_t step = scheme == pmtok::Scheme::compact ? 2 : 1;
    for (size_t i = 2; i + step <= size && d.phase() != pmtok::Decoder::Phase::done; i += step) {
        d.allowed(mask.data());
        bool any = false;
        for (size_t t = 0; t < vocab.size(); ++t) {
            const bool in_mask = (mask[t >> 6] >> (t & 63)) & 1;
            any = any || in_mask;
            PMTOK_FUZZ_ASSERT(d.accepts(pmtok::Token(t)) == in_mask, "accepts() and the mask disagree");
        }
        if (!any) {
            // The dead end of a crowded grid without a budget: faces that can never become a valid
            // M0 and no room for one more. Anything else is a broken promise.
            PMTOK_FUZZ_ASSERT(!options.max_tokens, "the mask emptied before <eos> with a budget");
            PMTOK_FUZZ_ASSERT(d.phase() == pmtok::Decoder::Phase::base && (d.position() - 1) % 9 == 0,
                              "the mask emptied outside an M0 face boundary");
            PMTOK_FUZZ_ASSERT(pmtok::check_oriented_manifold(d.mesh()) != pmtok::Rejection::none,
                              "the mask emptied although M0 is valid");
            return 0;
        }
        const uint32_t id = step == 2 ? uint32_t(data[i]) | uint32_t(data[i + 1]) << 8 : data[i];
        const pmtok::Token t = pmtok::Token(id % vocab.size());
        const size_t before = d.position();
        const bool ok = d.feed(t).ok();
        PMTOK_FUZZ_ASSERT(ok == bool((mask[t >> 6] >> (t & 63)) & 1), "feed() and the mask disagree");
        PMTOK_FUZZ_ASSERT(d.position() == before + (ok ? 1 : 0), "a refused token changed the decoder");
        if (ok && d.at_split_boundary() && d.splits_applied() > 0) {
            PMTOK_FUZZ_ASSERT(d.last_split_is_manifold(), "a vsplit broke the manifold");
            if (d.splits_applied() % 16 == 0)
                PMTOK_FUZZ_ASSERT(pmtok::check_oriented_manifold(d.mesh()) == pmtok::Rejection::none,
                                  "the mesh is not an oriented manifold");
        }
        if (options.max_tokens) PMTOK_FUZZ_ASSERT(d.position() <= options.max_tokens, "over the budget");
    }
    return 0;
}
