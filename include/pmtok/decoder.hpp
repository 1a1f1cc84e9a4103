// Replays tokens into meshes one token at a time and says which next tokens are valid, so a sampler
// can mask a model's logits. The mesh after every completed vsplit is a valid oriented manifold.
// The vocabulary's scheme (vertexregen or compact) says how the tokens are read.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pmtok/tokens.hpp"

namespace pmtok {

enum class DecodeError {
    none,
    after_eos,           // anything after <eos>
    expected_bos,        // the first token must be <bos>
    unexpected_token,    // a special token where it cannot stand (<pad>, <bos> inside, <nil> outside l/r ...)
    out_of_vocabulary,   // an id the vocabulary does not have (e.g. a coordinate >= bins)
    sep_mid_face,        // <sep> inside a face
    empty_base,          // <sep> before any face
    degenerate_face,     // an M0 face repeats a position
    base_edge_conflict,  // an M0 face reuses a directed edge, or gives an edge a third face
    invalid_base_mesh,   // at <sep>: M0 is not a valid oriented manifold
    not_canonical,       // at <sep>, with canonical_base on: M0 is not in canonical order
    eos_mid_split,       // <eos> inside a vsplit
    s_not_vertex,        // the coordinates so far match no vertex (compact: the number is no vertex's)
    l_not_neighbor,      // ... no neighbour of s (or <nil> where s is interior)
    r_not_neighbor,      // ... no valid r for this s and l
    t_occupied,          // ... only positions already taken
    grid_full,           // a vsplit cannot start: every grid position is taken
    eos_in_base,         // <eos> before <sep>: M0 is not finished (added last to keep the values)
    base_face_blocked,   // no M0 face can be finished from this coordinate on (every completion repeats
                         // a position or reuses a directed edge; only in a crowded grid), or with a
                         // token budget, every completion would touch M0 at a lone vertex
    over_budget,         // with DecoderOptions::max_tokens: the sequence could not end within the budget
    t_off_grid,          // compact: the offset token puts t outside the grid
    escape_in_reach,     // compact: t written as 3 coordinates although an offset token reaches it
    lr_not_pair,         // compact: the (l, r) number is not below the count of pairs s's ring has
    joint_required,      // compact layout 3: a skip and pair written as two numbers that have a joint token
};
const char* to_string(DecodeError error);

struct DecoderOptions {
    bool canonical_base = false;  // reject an M0 that is not in canonical order (for dataset checks)
    // A token budget for sampling (0: none). The decoder then refuses, and the mask leaves out, every
    // token after which the sequence could not end with <eos> within max_tokens tokens: a face starts
    // only with room for its 9 tokens, <sep> and <eos>; a vsplit only with room for its most tokens
    // (vertexregen: 12, though it may take 10; compact: 3 numbers of as many digits as the vertex
    // count needs, and 3 for t) and <eos>. So that <sep> is possible after every face, M0 then stays an oriented
    // manifold face by face: a face must share an edge with M0 at each corner M0 already has (no
    // face may touch M0 at a lone vertex). Sequences that grow M0 through such a state are refused.
    size_t max_tokens = 0;
};

struct FeedResult {
    DecodeError error = DecodeError::none;
    size_t position = 0;  // index of the token in the sequence
    bool ok() const { return error == DecodeError::none; }
};

// One decoder per sequence, used by one thread at a time: even its const calls (allowed, accepts)
// update internal caches. Decoders are independent of each other.
class Decoder {
public:
    enum class Phase { start, base, splits, done };

    // Throws pmtok::Error(invalid_argument) for an invalid vocabulary (see Vocabulary::validate).
    explicit Decoder(const Vocabulary& vocab = Vocabulary{}, DecoderOptions options = {});
    ~Decoder();
    Decoder(Decoder&&) noexcept;
    Decoder& operator=(Decoder&&) noexcept;

    // Accepts the token or rejects it; a rejected token leaves the decoder unchanged.
    FeedResult feed(Token token);
    // Sets bit t (word t / 64, bit t % 64) of `mask` exactly when feed(t) would accept t now; `mask`
    // has (vocab.size() + 63) / 64 words. Every accepted vsplit prefix, and every accepted M0 face
    // prefix, can be completed (docs/format.md).
    void allowed(uint64_t* mask) const;
    std::vector<uint64_t> allowed() const;
    bool accepts(Token token) const;  // feed's verdict without feeding

    Phase phase() const;
    size_t position() const;  // tokens accepted so far
    size_t splits_applied() const;
    bool at_split_boundary() const;  // in the split phase with no vsplit half-fed
    const Vocabulary& vocabulary() const;
    const DecoderOptions& options() const;

    // The current mesh: during M0, the faces completed so far (positions merged); after <sep>, the
    // mesh after the last completed vsplit.
    QuantizedMesh mesh() const;
    size_t face_count() const;  // mesh().faces.size(), without building the mesh
    // Re-proves that the mesh is still a valid oriented manifold after the last vsplit by checking
    // the star of every vertex it changed, in O(degree^2). The decoder guarantees this by
    // construction; verify_roundtrip calls it so datasets carry an independent proof.
    bool last_split_is_manifold() const;
    // M0 and the vsplits completed so far.
    ProgressiveMesh progressive() const;
    void reset();

private:
    friend ProgressiveMesh decode(const std::vector<Token>&, const Vocabulary&, DecoderOptions);
    struct State;
    std::unique_ptr<State> state_;
};

// B decoders stepped together, for batched sampling: one call feeds a token to every row, and one
// writes every row's mask as bytes, ready to be laid over a batch of logits.
class BatchDecoder {
public:
    enum class Step : uint8_t {
        accepted = 0,  // the token was fed
        finished = 1,  // the token was <eos>: the row is done
        refused = 2,   // the row refused the token and is unchanged (error() says why)
        done = 3,      // the row was done already; its token was ignored
    };
    // Throws pmtok::Error(invalid_argument) for an invalid vocabulary.
    BatchDecoder(size_t batch_size, const Vocabulary& vocab = Vocabulary{}, DecoderOptions options = {});

    size_t size() const { return rows_.size(); }
    const Vocabulary& vocabulary() const { return rows_.empty() ? vocab_ : rows_[0].vocabulary(); }
    const DecoderOptions& options() const { return options_; }
    // Feeds tokens[i] to row i and reports status[i]; ids outside [0, 65535] are refused.
    void step(const int64_t* tokens, Step* status);
    // Row i's mask into masks[i * stride .. i * stride + vocabulary().size()): 1 where the row accepts
    // the token, 0 elsewhere; a row that is done allows only <pad>, so a batch can go on padding it.
    void allowed(uint8_t* masks, size_t stride) const;
    Decoder& row(size_t i) { return rows_.at(i); }
    const Decoder& row(size_t i) const { return rows_.at(i); }
    DecodeError error(size_t i) const { return errors_.at(i); }  // why row i refused its last token
    void reset();

private:
    Vocabulary vocab_;
    DecoderOptions options_;
    std::vector<Decoder> rows_;
    std::vector<DecodeError> errors_;
    mutable std::vector<uint64_t> words_;
};

// Decodes a whole sequence (which must end with <eos>). Throws pmtok::Error(invalid_sequence) with
// the token position and reason. With options.max_tokens, a sequence is refused exactly when feeding
// it token by token to a Decoder with these options would refuse a token (over_budget and the
// budget's M0 rule included). All three functions throw invalid_argument for an invalid vocabulary.
ProgressiveMesh decode(const std::vector<Token>& tokens, const Vocabulary& vocab = Vocabulary{},
                       DecoderOptions options = {});
// The mesh after `splits` vsplits (all when larger than the sequence has). Reads, and so checks, the
// tokens only up to that level (under `options`, as feed() would): what follows may be anything
// (call decode() to check a whole file).
QuantizedMesh decode_level(const std::vector<Token>& tokens, const Vocabulary& vocab, size_t splits,
                           DecoderOptions options = {});
// The finest level whose face count is at most max_faces (M0 if even M0 is larger). Checks the tokens
// only up to that level, as decode_level does; of the next vsplit it only looks whether its l or r
// slot is <nil>, to count the faces it would add.
QuantizedMesh decode_max_faces(const std::vector<Token>& tokens, const Vocabulary& vocab, size_t max_faces,
                               DecoderOptions options = {});

}  // namespace pmtok
