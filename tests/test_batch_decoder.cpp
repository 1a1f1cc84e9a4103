// BatchDecoder: rows fed in lockstep behave exactly like separate decoders.
#include <gtest/gtest.h>

#include "generators.hpp"
#include "pmtok/decoder.hpp"
#include "pmtok/pipeline.hpp"

using namespace pmtok;

TEST(BatchDecoder, RowsMatchSeparateDecodersAndReportTheirEnds) {
    const uint32_t bins = 16;
    const Vocabulary vocab = Vocabulary::reference(bins);
    std::vector<std::vector<Token>> seqs;
    EncodeOptions o;
    o.bins = bins;
    for (const Mesh& m : {gen::icosphere(1), gen::grid(4), gen::torus(6, 4)}) seqs.push_back(encode_mesh(m, o).tokens);
    ASSERT_NE(seqs[0].size(), seqs[1].size());
    BatchDecoder batch(seqs.size(), vocab);
    std::vector<Decoder> single;
    for (size_t i = 0; i < seqs.size(); ++i) single.emplace_back(vocab);
    const size_t n = vocab.size(), stride = n + 7;  // a stride wider than the vocabulary is kept
    std::vector<uint8_t> masks(seqs.size() * stride, 0xAA);
    size_t longest = 0;
    for (const auto& s : seqs) longest = std::max(longest, s.size());
    std::vector<BatchDecoder::Step> status(seqs.size());
    for (size_t step = 0; step <= longest; ++step) {
        batch.allowed(masks.data(), stride);
        std::vector<int64_t> tokens(seqs.size());
        for (size_t i = 0; i < seqs.size(); ++i) {
            const bool done = step >= seqs[i].size();
            if (done) {
                for (size_t t = 0; t < n; ++t) ASSERT_EQ(masks[i * stride + t], t == vocab.pad) << i << " " << t;
            } else {
                const std::vector<uint64_t> words = single[i].allowed();
                for (size_t t = 0; t < n; ++t)
                    ASSERT_EQ(masks[i * stride + t], (words[t >> 6] >> (t & 63)) & 1) << "row " << i << " token " << t;
            }
            ASSERT_EQ(masks[i * stride + n], 0xAA);  // past the vocabulary: untouched
            tokens[i] = done ? vocab.pad : seqs[i][step];
            if (!done) single[i].feed(seqs[i][step]);
        }
        batch.step(tokens.data(), status.data());
        for (size_t i = 0; i < seqs.size(); ++i) {
            const BatchDecoder::Step want = step >= seqs[i].size()       ? BatchDecoder::Step::done
                                            : step + 1 == seqs[i].size() ? BatchDecoder::Step::finished
                                                                         : BatchDecoder::Step::accepted;
            ASSERT_EQ(status[i], want) << "row " << i << " step " << step;
        }
    }
    for (size_t i = 0; i < seqs.size(); ++i) EXPECT_TRUE(same_mesh(batch.row(i).mesh(), single[i].mesh()));
}

TEST(BatchDecoder, ARefusedTokenLeavesTheRowUnchanged) {
    const Vocabulary vocab = Vocabulary::reference(8);
    BatchDecoder batch(2, vocab);
    std::vector<BatchDecoder::Step> status(2);
    const int64_t first[] = {vocab.bos, vocab.eos};
    batch.step(first, status.data());
    EXPECT_EQ(status[0], BatchDecoder::Step::accepted);
    EXPECT_EQ(status[1], BatchDecoder::Step::refused);
    EXPECT_EQ(batch.error(1), DecodeError::expected_bos);
    EXPECT_EQ(batch.row(1).position(), 0u);
    const int64_t out_of_range[] = {-1, 70000};
    batch.step(out_of_range, status.data());
    EXPECT_EQ(status[0], BatchDecoder::Step::refused);
    EXPECT_EQ(batch.error(0), DecodeError::out_of_vocabulary);
    EXPECT_EQ(batch.row(0).position(), 1u);
    batch.reset();
    EXPECT_EQ(batch.row(0).position(), 0u);
}
