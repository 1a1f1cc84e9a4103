// The decoder state machine's frame: <bos>, the M0 phase (base_phase), <sep>, the split phase of the
// vocabulary's scheme (split_phase), <eos>, and the token budget over all of them. check() is the
// single verdict on a token; feed() and allowed() are both built on it (the phases' masks set
// exactly the tokens their checks accept), so the mask is exactly what feed accepts.
#include "pmtok/decoder.hpp"

#include <algorithm>
#include <type_traits>

#include "pmtok/error.hpp"
#include "pmtok/prepare.hpp"
#include "decoder/base_phase.hpp"
#include "decoder/mask_bits.hpp"
#include "decoder/split_phase.hpp"

namespace pmtok {

const char* to_string(DecodeError e) {
    switch (e) {
        case DecodeError::none: return "none";
        case DecodeError::after_eos: return "after_eos";
        case DecodeError::expected_bos: return "expected_bos";
        case DecodeError::unexpected_token: return "unexpected_token";
        case DecodeError::out_of_vocabulary: return "out_of_vocabulary";
        case DecodeError::sep_mid_face: return "sep_mid_face";
        case DecodeError::empty_base: return "empty_base";
        case DecodeError::degenerate_face: return "degenerate_face";
        case DecodeError::base_edge_conflict: return "base_edge_conflict";
        case DecodeError::invalid_base_mesh: return "invalid_base_mesh";
        case DecodeError::not_canonical: return "not_canonical";
        case DecodeError::eos_mid_split: return "eos_mid_split";
        case DecodeError::eos_in_base: return "eos_in_base";
        case DecodeError::base_face_blocked: return "base_face_blocked";
        case DecodeError::s_not_vertex: return "s_not_vertex";
        case DecodeError::l_not_neighbor: return "l_not_neighbor";
        case DecodeError::r_not_neighbor: return "r_not_neighbor";
        case DecodeError::t_occupied: return "t_occupied";
        case DecodeError::grid_full: return "grid_full";
        case DecodeError::over_budget: return "over_budget";
        case DecodeError::t_off_grid: return "t_off_grid";
        case DecodeError::escape_in_reach: return "escape_in_reach";
        case DecodeError::lr_not_pair: return "lr_not_pair";
        case DecodeError::joint_required: return "joint_required";
    }
    return "unknown";
}

struct Decoder::State {
    Vocabulary vocab;
    DecoderOptions options;
    Phase phase = Phase::start;
    size_t position = 0;
    size_t vocab_size;
    BasePhase base_phase;
    QuantizedMesh base;                  // M0 once <sep> is accepted
    std::unique_ptr<SplitPhase> splits;  // from <sep> on

    State(const Vocabulary& v, DecoderOptions o)
        : vocab(v),
          options(o),
          vocab_size((v.validate(), v.size())),
          base_phase(v, o.max_tokens > 0, o.canonical_base) {}

    void start_splits() {
        base = base_phase.base();
        GridOccupancy occupancy = base_phase.take_occupancy();
        splits = is_compact(vocab.scheme) ? make_compact_splits(vocab, base, std::move(occupancy))
                                                 : make_vertexregen_splits(vocab, base, std::move(occupancy));
        phase = Phase::splits;
        base_phase = BasePhase(vocab, false, false);  // M0's bookkeeping is no longer needed
    }
    bool at_split_boundary() const { return phase == Phase::splits && splits->at_boundary(); }

    // ---- the one verdict ---------------------------------------------------------------------

    // With a budget: can `needed` more tokens, this one included, still be taken?
    bool within_budget(size_t needed) const {
        return options.max_tokens == 0 || position + needed <= options.max_tokens;
    }
    // The budget's verdict on starting a face (9 tokens, then <sep> <eos>), a vsplit (its most
    // tokens, then <eos>), or the sequence (<bos>, a face, <sep>, <eos>); what is started can always
    // be finished.
    bool budget_allows(Token t) const {
        if (options.max_tokens == 0) return true;
        switch (phase) {
            case Phase::start: return within_budget(12);
            case Phase::base:
                return t == vocab.sep ? within_budget(2) : !base_phase.at_face_start() || within_budget(11);
            case Phase::splits:
                return t == vocab.eos || !splits->at_boundary() || splits->split_fits(position, options.max_tokens);
            case Phase::done: return true;
        }
        return true;
    }

    DecodeError check(Token t) const {
        const DecodeError e = check_rules(t);
        if (e == DecodeError::none && !budget_allows(t)) return DecodeError::over_budget;
        return e;
    }

    DecodeError check_rules(Token t) const {
        if (t >= vocab_size) return DecodeError::out_of_vocabulary;
        switch (phase) {
            case Phase::done: return DecodeError::after_eos;
            case Phase::start: return t == vocab.bos ? DecodeError::none : DecodeError::expected_bos;
            case Phase::base:
                if (t == vocab.sep) return base_phase.check_sep();
                if (t == vocab.eos) return DecodeError::eos_in_base;
                if (!vocab.is_coord(t)) return DecodeError::unexpected_token;
                return base_phase.check_coord(t);
            case Phase::splits:
                if (t == vocab.eos) return splits->at_boundary() ? DecodeError::none : DecodeError::eos_mid_split;
                return splits->check(t);
        }
        return DecodeError::unexpected_token;
    }

    void advance(Token t) {
        ++position;
        switch (phase) {
            case Phase::start: phase = Phase::base; return;
            case Phase::base:
                if (t == vocab.sep) return start_splits();
                return base_phase.advance(t);
            case Phase::splits:
                if (t == vocab.eos) phase = Phase::done;
                else splits->advance(t);
                return;
            case Phase::done: return;
        }
    }

    // Whole vsplits from tokens[from] on, skipping the per-token bookkeeping masks need where the
    // scheme can, under the same budget as feed(); false at the first problem.
    bool bulk_splits(const std::vector<Token>& tokens, size_t from) {
        if (!splits->bulk(tokens, from, options.max_tokens)) return false;
        phase = Phase::done;
        position = tokens.size();
        return true;
    }

    // ---- the mask ----------------------------------------------------------------------------

    void fill(uint64_t* mask) const {
        std::fill(mask, mask + (vocab_size + 63) / 64, 0);
        switch (phase) {
            case Phase::done: return;
            case Phase::start:
                if (budget_allows(vocab.bos)) allow(mask, vocab.bos);
                return;
            case Phase::base: {
                const bool face_start = base_phase.at_face_start();
                if (face_start && base_phase.check_sep() == DecodeError::none && budget_allows(vocab.sep))
                    allow(mask, vocab.sep);
                if (face_start && !within_budget(11)) return;  // no room for another face
                return base_phase.allow_coords(mask);
            }
            case Phase::splits:
                if (splits->at_boundary()) {
                    allow(mask, vocab.eos);
                    if (!splits->split_fits(position, options.max_tokens)) return;
                }
                return splits->fill(mask);
        }
    }
};

Decoder::Decoder(const Vocabulary& vocab, DecoderOptions options) : state_(std::make_unique<State>(vocab, options)) {}
Decoder::~Decoder() = default;
Decoder::Decoder(Decoder&&) noexcept = default;
Decoder& Decoder::operator=(Decoder&&) noexcept = default;

FeedResult Decoder::feed(Token token) {
    FeedResult r{state_->check(token), state_->position};
    if (r.ok()) state_->advance(token);
    return r;
}
bool Decoder::accepts(Token token) const { return state_->check(token) == DecodeError::none; }
void Decoder::allowed(uint64_t* mask) const { state_->fill(mask); }
std::vector<uint64_t> Decoder::allowed() const {
    std::vector<uint64_t> mask((state_->vocab.size() + 63) / 64);
    state_->fill(mask.data());
    return mask;
}

Decoder::Phase Decoder::phase() const { return state_->phase; }
size_t Decoder::position() const { return state_->position; }
size_t Decoder::splits_applied() const { return state_->splits ? state_->splits->splits().size() : 0; }
bool Decoder::at_split_boundary() const { return state_->at_split_boundary(); }
const Vocabulary& Decoder::vocabulary() const { return state_->vocab; }
const DecoderOptions& Decoder::options() const { return state_->options; }

size_t Decoder::face_count() const {
    const State& s = *state_;
    return s.splits ? s.splits->mesh().faces().size() : s.base_phase.faces().size();
}

QuantizedMesh Decoder::mesh() const {
    const State& s = *state_;
    if (s.phase == Phase::start || s.phase == Phase::base)
        return QuantizedMesh{s.vocab.bins, s.base_phase.positions(), s.base_phase.faces()};
    return QuantizedMesh{s.vocab.bins, s.splits->mesh().positions(), s.splits->mesh().faces()};
}

namespace {

// A decoder state's progressive mesh: copied from a live state, moved from one about to go.
template <typename State>
ProgressiveMesh progressive_of(State&& s) {
    constexpr bool move = !std::is_lvalue_reference<State>::value;
    ProgressiveMesh pm;
    pm.base = std::forward<State>(s).base;
    pm.base.bins = s.vocab.bins;
    if (!s.splits) return pm;
    if constexpr (move) pm.splits = s.splits->take_splits();
    else pm.splits = s.splits->splits();
    return pm;
}

}  // namespace

ProgressiveMesh Decoder::progressive() const { return progressive_of(*state_); }

bool Decoder::last_split_is_manifold() const {
    return state_->phase == Phase::start || state_->phase == Phase::base ||
           state_->splits->mesh().last_split_is_manifold();
}

void Decoder::reset() { state_ = std::make_unique<State>(state_->vocab, state_->options); }

namespace {

// Feeds tokens until `stop` says enough (after a completed vsplit) or the sequence ends.
template <typename Stop>
Decoder run(const std::vector<Token>& tokens, const Vocabulary& vocab, DecoderOptions options, Stop stop) {
    Decoder d(vocab, options);
    for (size_t i = 0; i < tokens.size(); ++i) {
        const FeedResult r = d.feed(tokens[i]);
        if (!r.ok())
            throw Error(ErrorKind::invalid_sequence, "token " + std::to_string(i) + " (id " +
                                                         std::to_string(tokens[i]) + "): " + to_string(r.error));
        if (d.at_split_boundary() && stop(d)) return d;
    }
    if (d.phase() != Decoder::Phase::done)
        throw Error(ErrorKind::invalid_sequence,
                    "the sequence ends after " + std::to_string(tokens.size()) + " tokens without <eos>");
    return d;
}

}  // namespace

ProgressiveMesh decode(const std::vector<Token>& tokens, const Vocabulary& vocab, DecoderOptions options) {
    // M0 through the state machine, then whole vsplits at once; on any problem, replay token by token
    // so the error names the exact token and reason.
    Decoder d(vocab, options);
    size_t i = 0;
    while (i < tokens.size() && d.phase() != Decoder::Phase::splits && d.feed(tokens[i]).ok()) ++i;
    if (d.phase() != Decoder::Phase::splits || !d.state_->bulk_splits(tokens, i))
        d = run(tokens, vocab, options, [](const Decoder&) { return false; });
    return progressive_of(std::move(*d.state_));
}

QuantizedMesh decode_level(const std::vector<Token>& tokens, const Vocabulary& vocab, size_t splits,
                           DecoderOptions options) {
    return run(tokens, vocab, options, [&](const Decoder& d) { return d.splits_applied() >= splits; }).mesh();
}

QuantizedMesh decode_max_faces(const std::vector<Token>& tokens, const Vocabulary& vocab, size_t max_faces,
                               DecoderOptions options) {
    if (is_compact(vocab.scheme)) {
        // Whether a compact vsplit is a border split depends on the ring of its s, so its faces are
        // known only once it is read: find the first level over the budget, then decode the one before.
        size_t over = size_t(-1);
        run(tokens, vocab, options, [&](const Decoder& d) {
            if (d.face_count() <= max_faces) return false;
            over = d.splits_applied();
            return true;
        });
        return decode_level(tokens, vocab, over == 0 ? 0 : over - 1, options);
    }
    // One pass: at each vsplit boundary, peek whether the next vsplit (a <nil> at its l or r slot
    // makes it a border split, adding one face instead of two) would exceed the budget.
    size_t faces = 0;
    return run(tokens, vocab, options,
               [&](const Decoder& d) {
                   if (d.splits_applied() == 0) faces = d.mesh().faces.size();  // M0, once
                   const size_t i = d.position();
                   if (i >= tokens.size() || tokens[i] == vocab.eos) return false;
                   const bool border = (i + 3 < tokens.size() && tokens[i + 3] == vocab.nil) ||
                                       (i + 6 < tokens.size() && tokens[i + 6] == vocab.nil);
                   const size_t grown = faces + (border ? 1 : 2);
                   if (grown > max_faces) return true;
                   faces = grown;
                   return false;
               })
        .mesh();
}

}  // namespace pmtok
