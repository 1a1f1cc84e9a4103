// The decoder state machine. check() is the single verdict on a token; feed() and allowed() are
// both built on it (allowed() only skips candidates check() would refuse for a cheaper reason), so
// the mask is exactly what feed accepts.
#include "pmtok/decoder.hpp"

#include <algorithm>

#include "pmtok/error.hpp"
#include "pmtok/prepare.hpp"
#include "decoder/base_builder.hpp"
#include "progressive/replay.hpp"
#include "util/flat_map.hpp"
#include "util/huge_pages.hpp"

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
    }
    return "unknown";
}

namespace {
constexpr uint32_t kNil = ReplayMesh::kNil;
}  // namespace

struct Decoder::State {
    Vocabulary vocab;
    DecoderOptions options;
    Phase phase = Phase::start;
    size_t position = 0;
    uint16_t pending[12] = {};  // coordinates of the face (M0) or vsplit being read
    int slot = 0;               // how many of them (a <nil> counts as a whole point: slot jumps by 3)

    // M0 under construction.
    BaseBuilder builder;
    mutable std::vector<uint16_t> exceptions;  // fill(): the values verdict_default() leaves to check()
    std::vector<uint16_t> base_coords;  // as received, for the canonical check
    mutable size_t validated_faces = size_t(-1);
    mutable DecodeError validated_verdict = DecodeError::none;
    QuantizedMesh base;  // M0 once <sep> is accepted

    // Split phase.
    ReplayMesh mesh;
    GridOccupancy occupancy;  // M0's, taken over at <sep>
    std::vector<uint32_t> ring;         // neighbours of s
    bool ring_boundary = false;
    uint32_t s = kNil, l = kNil, r = kNil;
    std::vector<VSplit> splits;

    size_t vocab_size;
    mutable uint32_t found = kNil;  // the vertex check() matched at slots 2, 5, 8; advance() reuses it

    State(const Vocabulary& v, DecoderOptions o) : vocab(v), options(o), builder(v.bins, o.max_tokens > 0) {
        vocab.validate();
        vocab_size = vocab.size();
    }

    // ---- M0 ----------------------------------------------------------------------------------

    // The face being read: its corners so far, and which coordinate comes next.
    void pending_face(GridPoint face[3]) const {
        for (int i = 0; i < 9; ++i) face[i / 3][i % 3] = pending[i];
    }
    // The verdict on the next coordinate of an M0 face: a face the rules allow must still exist.
    DecodeError check_base_coord(uint16_t value) const {
        GridPoint face[3];
        pending_face(face);
        switch (builder.check(face, slot / 3, slot % 3, value)) {
            case BaseBuilder::Verdict::ok: return DecodeError::none;
            case BaseBuilder::Verdict::degenerate: return DecodeError::degenerate_face;
            case BaseBuilder::Verdict::edge_conflict: return DecodeError::base_edge_conflict;
            case BaseBuilder::Verdict::blocked: break;
        }
        return DecodeError::base_face_blocked;
    }

    DecodeError check_sep() const {
        if (slot != 0) return DecodeError::sep_mid_face;
        if (builder.faces().empty()) return DecodeError::empty_base;
        if (validated_faces != builder.faces().size()) {
            validated_faces = builder.faces().size();
            const QuantizedMesh m{vocab.bins, builder.positions(), builder.faces()};
            validated_verdict = check_oriented_manifold(m) != Rejection::none ? DecodeError::invalid_base_mesh
                                                                              : DecodeError::none;
            if (validated_verdict == DecodeError::none && options.canonical_base) {
                const QuantizedMesh c = canonical_base(m);
                size_t i = 0;
                bool same = c.faces.size() * 9 == base_coords.size();
                for (size_t f = 0; same && f < c.faces.size(); ++f)
                    for (uint32_t v : c.faces[f])
                        for (uint16_t x : c.positions[v]) same = same && base_coords[i++] == x;
                if (!same) validated_verdict = DecodeError::not_canonical;
            }
        }
        return validated_verdict;
    }

    void start_splits() {
        base = QuantizedMesh{vocab.bins, builder.positions(), builder.faces()};
        mesh = ReplayMesh(base);
        occupancy = builder.take_occupancy();
        phase = Phase::splits;
        builder = BaseBuilder();  // M0's bookkeeping is no longer needed
    }

    // ---- splits ------------------------------------------------------------------------------

    bool grid_full() const { return uint64_t(mesh.positions().size()) >= uint64_t(vocab.bins) * vocab.bins * vocab.bins; }

    // Does some candidate (a ring vertex other than `exclude`) match the coordinates read so far
    // for the point starting at slot `first`, extended by value `c`?
    uint32_t match_ring(int first, uint16_t c, uint32_t exclude) const {
        const int k = slot - first;  // coordinates of this point already read
        for (uint32_t v : ring) {
            if (v == exclude) continue;
            const GridPoint& p = mesh.positions()[v];
            bool ok = p[k] == c;
            for (int i = 0; ok && i < k; ++i) ok = p[i] == pending[first + i];
            if (ok) return v;
        }
        return kNil;
    }

    DecodeError check_split_coord(uint16_t c) const {
        switch (slot) {
            case 0: return grid_full() ? DecodeError::grid_full : (occupancy.in_plane(c) ? DecodeError::none : DecodeError::s_not_vertex);
            case 1: return occupancy.in_column(pending[0], c) ? DecodeError::none : DecodeError::s_not_vertex;
            case 2: return (found = mesh.find({pending[0], pending[1], c})) != kNil ? DecodeError::none : DecodeError::s_not_vertex;
            case 3: case 4: case 5:
                return (found = match_ring(3, c, kNil)) != kNil ? DecodeError::none : DecodeError::l_not_neighbor;
            case 6: case 7: case 8:
                return (found = match_ring(6, c, l)) != kNil ? DecodeError::none : DecodeError::r_not_neighbor;
            case 9: return uint64_t(occupancy.in_plane(c)) < uint64_t(vocab.bins) * vocab.bins ? DecodeError::none : DecodeError::t_occupied;
            case 10: return occupancy.in_column(pending[9], c) < vocab.bins ? DecodeError::none : DecodeError::t_occupied;
            default: return mesh.find({pending[9], pending[10], c}) == kNil ? DecodeError::none : DecodeError::t_occupied;
        }
    }

    void advance_split_coord(uint16_t c) {
        switch (slot) {
            case 2:
                s = found;  // check() just found it for this very token
                mesh.ring(s, ring, ring_boundary);
                break;
            case 5: l = found; break;
            case 8: r = found; break;
            case 11: {
                const GridPoint t{pending[9], pending[10], c};
                VSplit v;
                v.s = mesh.positions()[s], v.t = t;
                v.has_l = l != kNil, v.has_r = r != kNil;
                if (v.has_l) v.l = mesh.positions()[l];
                if (v.has_r) v.r = mesh.positions()[r];
                mesh.apply(s, l, r, t);
                occupancy.add(t);
                splits.push_back(v);
                slot = 0;
                s = l = r = kNil;
                return;
            }
            default: break;
        }
        pending[slot++] = c;
    }

    // ---- the one verdict ---------------------------------------------------------------------

    // With a budget: can `needed` more tokens, this one included, still be taken?
    bool within_budget(size_t needed) const { return options.max_tokens == 0 || position + needed <= options.max_tokens; }
    // The budget's verdict on starting a face (9 tokens, then <sep> <eos>), a vsplit (12, then <eos>),
    // or the sequence (<bos>, a face, <sep>, <eos>); what is started can always be finished.
    bool budget_allows(Token t) const {
        if (options.max_tokens == 0) return true;
        switch (phase) {
            case Phase::start: return within_budget(12);
            case Phase::base: return t == vocab.sep ? within_budget(2) : slot != 0 || within_budget(11);
            case Phase::splits: return t == vocab.eos || slot != 0 || within_budget(13);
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
        const bool coord = vocab.is_coord(t);
        switch (phase) {
            case Phase::done: return DecodeError::after_eos;
            case Phase::start: return t == vocab.bos ? DecodeError::none : DecodeError::expected_bos;
            case Phase::base:
                if (t == vocab.sep) return check_sep();
                if (t == vocab.eos) return DecodeError::eos_in_base;
                if (!coord) return DecodeError::unexpected_token;
                return check_base_coord(vocab.value(t));
            case Phase::splits:
                if (t == vocab.eos) return slot == 0 ? DecodeError::none : DecodeError::eos_mid_split;
                if (t == vocab.nil) {
                    if (slot == 3) return ring_boundary ? DecodeError::none : DecodeError::l_not_neighbor;
                    if (slot == 6) return (ring_boundary && l != kNil) ? DecodeError::none : DecodeError::r_not_neighbor;
                    return DecodeError::unexpected_token;
                }
                if (!coord) return DecodeError::unexpected_token;
                return check_split_coord(vocab.value(t));
        }
        return DecodeError::unexpected_token;
    }

    void advance(Token t) {
        ++position;
        switch (phase) {
            case Phase::start: phase = Phase::base; return;
            case Phase::base:
                if (t == vocab.sep) return start_splits();
                base_coords.push_back(vocab.value(t));
                pending[slot++] = vocab.value(t);
                if (slot == 9) {
                    GridPoint face[3];
                    pending_face(face);
                    builder.add_face(face);
                    slot = 0;
                }
                return;
            case Phase::splits:
                if (t == vocab.eos) {
                    phase = Phase::done;
                    return;
                }
                if (t == vocab.nil) {  // a whole point; l stays kNil / r stays kNil
                    slot += 3;
                    return;
                }
                advance_split_coord(vocab.value(t));
                return;
            case Phase::done: return;
        }
    }

    // ---- whole sequences -----------------------------------------------------------------------

    // Reads whole vsplits from tokens[from] on into `splits`, checking only the token syntax;
    // true when they end with the last token, an <eos>.
    bool parse_splits(const std::vector<Token>& tokens, size_t from) {
        const size_t n = tokens.size();
        reserve_huge(splits, splits.size() + (n - from) / 10 + 1);
        size_t i = from;
        auto point = [&](GridPoint& p) {
            if (i + 3 > n) return false;
            for (int k = 0; k < 3; ++k) {
                if (!vocab.is_coord(tokens[i + k])) return false;
                p[k] = vocab.value(tokens[i + k]);
            }
            i += 3;
            return true;
        };
        auto neighbour = [&](GridPoint& p, bool& has) {
            has = !(i < n && tokens[i] == vocab.nil);
            return has ? point(p) : (++i, true);
        };
        while (i < n && tokens[i] != vocab.eos) {
            VSplit v;
            if (!point(v.s) || !neighbour(v.l, v.has_l) || !neighbour(v.r, v.has_r) || !point(v.t)) return false;
            splits.push_back(v);
        }
        return i + 1 == n;
    }

    // Applies whole vsplits from tokens[from] on, straight on the replay mesh, skipping the per-token
    // bookkeeping masks need. Returns false at the first problem (the caller then replays token by
    // token to name it); true when the sequence ended with <eos>. Accepts exactly what feed() does.
    bool bulk_splits(const std::vector<Token>& tokens, size_t from) {
        const size_t first = splits.size();
        if (!parse_splits(tokens, from)) return false;
        const size_t count = splits.size() - first;
        mesh.reserve(mesh.positions().size() + count, mesh.faces().size() + 2 * count);
        if (mesh.apply(splits.data() + first, count) != count) return false;
        phase = Phase::done;
        position = tokens.size();
        return true;
    }

    // ---- the mask ----------------------------------------------------------------------------

    void allow(uint64_t* mask, Token t) const { mask[t >> 6] |= uint64_t(1) << (t & 63); }
    void forbid(uint64_t* mask, Token t) const { mask[t >> 6] &= ~(uint64_t(1) << (t & 63)); }
    void allow_coords(uint64_t* mask) const {  // bits [coord_offset, coord_offset + bins), a word at a time
        size_t lo = vocab.coord_offset;
        const size_t hi = lo + vocab.bins;
        for (; lo < hi && (lo & 63); ++lo) mask[lo >> 6] |= uint64_t(1) << (lo & 63);
        for (; lo + 64 <= hi; lo += 64) mask[lo >> 6] = ~uint64_t(0);
        for (; lo < hi; ++lo) mask[lo >> 6] |= uint64_t(1) << (lo & 63);
    }
    void allow_ring(uint64_t* mask, int first, uint32_t exclude) const {
        const int k = slot - first;
        for (uint32_t v : ring) {
            if (v == exclude) continue;
            const GridPoint& p = mesh.positions()[v];
            bool ok = true;
            for (int i = 0; ok && i < k; ++i) ok = p[i] == pending[first + i];
            if (ok) allow(mask, vocab.coord(p[k]));
        }
    }

    void allow_base_coords(uint64_t* mask) const {
        GridPoint face[3];
        pending_face(face);
        exceptions.clear();
        switch (builder.verdict_default(face, slot / 3, slot % 3, exceptions)) {
            case BaseBuilder::Default::ok:
                allow_coords(mask);
                for (uint16_t q : exceptions)
                    if (check_base_coord(q) != DecodeError::none) forbid(mask, vocab.coord(q));
                return;
            case BaseBuilder::Default::refused:
                for (uint16_t q : exceptions)
                    if (check_base_coord(q) == DecodeError::none) allow(mask, vocab.coord(q));
                return;
            case BaseBuilder::Default::each:
                for (uint32_t q = 0; q < vocab.bins; ++q)
                    if (check_base_coord(uint16_t(q)) == DecodeError::none) allow(mask, vocab.coord(uint16_t(q)));
        }
    }

    void fill(uint64_t* mask) const {
        std::fill(mask, mask + (vocab_size + 63) / 64, 0);
        switch (phase) {
            case Phase::done: return;
            case Phase::start:
                if (budget_allows(vocab.bos)) allow(mask, vocab.bos);
                return;
            case Phase::base:
                if (slot == 0 && check_sep() == DecodeError::none && budget_allows(vocab.sep)) allow(mask, vocab.sep);
                if (slot == 0 && !within_budget(11)) return;  // no room for another face
                return allow_base_coords(mask);
            case Phase::splits: break;
        }
        switch (slot) {
            case 0:
                allow(mask, vocab.eos);
                if (grid_full() || !within_budget(13)) return;
                for (uint16_t x : occupancy.xs()) allow(mask, vocab.coord(x));
                return;
            case 3: case 4: case 5:
                if (slot == 3 && ring_boundary) allow(mask, vocab.nil);
                return allow_ring(mask, 3, kNil);
            case 6: case 7: case 8:
                if (slot == 6 && ring_boundary && l != kNil) allow(mask, vocab.nil);
                return allow_ring(mask, 6, l);
            case 1:
                for (uint16_t y : occupancy.ys(pending[0])) allow(mask, vocab.coord(y));
                return;
            case 2:
                for (uint16_t z : occupancy.column(pending[0], pending[1])) allow(mask, vocab.coord(z));
                return;
            case 9:  // every x but those whose plane is full
                allow_coords(mask);
                for (uint16_t x : occupancy.full_xs()) forbid(mask, vocab.coord(x));
                return;
            case 10:  // every y but those whose column is full
                allow_coords(mask);
                for (uint16_t y : occupancy.ys(pending[9]))
                    if (occupancy.in_column(pending[9], y) >= vocab.bins) forbid(mask, vocab.coord(y));
                return;
            default:  // 11: every z not taken
                allow_coords(mask);
                for (uint16_t z : occupancy.column(pending[9], pending[10])) forbid(mask, vocab.coord(z));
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
size_t Decoder::splits_applied() const { return state_->splits.size(); }
bool Decoder::at_split_boundary() const { return state_->phase == Phase::splits && state_->slot == 0; }
const Vocabulary& Decoder::vocabulary() const { return state_->vocab; }

QuantizedMesh Decoder::mesh() const {
    const State& s = *state_;
    if (s.phase == Phase::start || s.phase == Phase::base)
        return QuantizedMesh{s.vocab.bins, s.builder.positions(), s.builder.faces()};
    return QuantizedMesh{s.vocab.bins, s.mesh.positions(), s.mesh.faces()};
}

namespace {

// A decoder state's progressive mesh: copied from a live state, moved from one about to go.
template <typename State>
ProgressiveMesh progressive_of(State&& s) {
    ProgressiveMesh pm;
    pm.base = std::forward<State>(s).base;
    pm.base.bins = s.vocab.bins;
    pm.splits = std::forward<State>(s).splits;
    return pm;
}

}  // namespace

ProgressiveMesh Decoder::progressive() const { return progressive_of(*state_); }

bool Decoder::last_split_is_manifold() const {
    return state_->phase == Phase::start || state_->phase == Phase::base || state_->mesh.last_split_is_manifold();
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
            throw Error(ErrorKind::invalid_sequence,
                        "token " + std::to_string(i) + " (id " + std::to_string(tokens[i]) + "): " + to_string(r.error));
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

QuantizedMesh decode_level(const std::vector<Token>& tokens, const Vocabulary& vocab, size_t splits) {
    return run(tokens, vocab, {}, [&](const Decoder& d) { return d.splits_applied() >= splits; }).mesh();
}

QuantizedMesh decode_max_faces(const std::vector<Token>& tokens, const Vocabulary& vocab, size_t max_faces) {
    // One pass: at each vsplit boundary, peek whether the next vsplit (a <nil> at its l or r slot
    // makes it a border split, adding one face instead of two) would exceed the budget.
    size_t faces = 0;
    return run(tokens, vocab, {},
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
