// The compact split phase (docs/format.md, "The compact scheme"): s as a skip from the previous s
// (layouts 2 and 3) or a vertex number (compact-v1), both below the vertex count, l and r as
// one number (their places in s's canonical ring, <nil> included), in layout 3 both in one joint
// token when the skip and the pair are small, t as one offset token from the
// anchor, a block token and an offset within the block, or, beyond the blocks' reach, 3 coordinates. Numbers are digit
// tokens: high* low, no leading zero. Every number below its bound is valid, so a number's check is a range check.
#include <algorithm>
#include <array>

#include "decoder/mask_bits.hpp"
#include "decoder/split_phase.hpp"
#include "tokens/compact_layout.hpp"

namespace pmtok {
namespace {

constexpr uint32_t kNil = ReplayMesh::kNil;

class CompactSplits final : public SplitPhase {
public:
    CompactSplits(const Vocabulary& vocab, const QuantizedMesh& base, GridOccupancy occupancy)
        : SplitPhase(vocab, base, std::move(occupancy)) {
        // Each offset token's step and each block's centre relative to the anchor, so masks and
        // checks need no division.
        delta_steps_.resize(vocab.delta_count());
        for (uint32_t i = 0; i < vocab.delta_count(); ++i) delta_steps_[i] = compact::delta_offset(vocab, i);
        block_steps_.resize(vocab.coarse_count());
        for (uint32_t i = 0; i < vocab.coarse_count(); ++i) {
            const compact::GridOffset c = compact::coarse_of(vocab, i);
            for (int a = 0; a < 3; ++a) block_steps_[i][a] = side() * c[a];
        }
        if (vocab.joint_count()) {
            places_.assign(mesh_.positions().size(), 0);  // kept sized by advance_t
            for (uint32_t m = 0; m < kLanes; ++m) {
                const uint64_t pairs = m ? uint64_t(m) * (m - 1) : 0;
                lane_bits_[m] = pairs >= 64 ? ~uint64_t(0) : (uint64_t(1) << pairs) - 1;
                if (vocab.joint_pairs() < 64) lane_bits_[m] &= (uint64_t(1) << vocab.joint_pairs()) - 1;
                lane_alone_[m] = pairs > vocab.joint_pairs();
            }
        }
        if (vocab.bins <= kDenseBins) {
            row_words_ = (vocab.bins + 63) / 64;
            dense_.assign(size_t(vocab.bins) * vocab.bins * row_words_ + 1, 0);  // + 1: see row_bits
            while ((vocab.bins - 1) >> chunk_shift_ >= 16) ++chunk_shift_;
            chunk_count_ = ((vocab.bins - 1) >> chunk_shift_) + 1;
            chunk_rows_.assign(size_t(vocab.bins) * chunk_count_ * row_words_ + 1, 0);
            row_chunks_.assign(size_t(vocab.bins) * vocab.bins, 0);
            for (const GridPoint& p : mesh_.positions()) occupy(p);
        }
    }

    DecodeError check(Token t) const override {
        if (field_ == Field::t) return check_t(t);
        const bool starts = field_ == Field::s && digits_ == 0;
        if (starts && grid_full() && (vocab_.is_joint(t) || vocab_.is_low(t) || vocab_.is_high(t)))
            return DecodeError::grid_full;
        if (starts && vocab_.is_joint(t)) return check_joint(t - vocab_.joint_offset());
        if (!vocab_.is_low(t) && !vocab_.is_high(t)) return DecodeError::unexpected_token;
        if (field_ == Field::lr) return number_ok(t, least_pair_, pairs_) ? DecodeError::none : DecodeError::lr_not_pair;
        if (!number_ok(t, 0, mesh_.positions().size())) return DecodeError::s_not_vertex;
        if (starts && vocab_.is_low(t) && !separate_skip_ok(t - vocab_.low_offset)) return DecodeError::joint_required;
        return DecodeError::none;
    }

    void advance(Token t) override {
        if (field_ == Field::t) return advance_t(t);
        if (field_ == Field::s && digits_ == 0 && vocab_.is_joint(t)) {
            const uint32_t i = t - vocab_.joint_offset();
            take_s(i / vocab_.joint_pairs());
            return take_pair(i % vocab_.joint_pairs());
        }
        if (vocab_.is_high(t)) {
            value_ = value_ * vocab_.digit_base + (t - vocab_.high_offset);
            ++digits_;
            return;
        }
        const uint64_t v = value_ * vocab_.digit_base + (t - vocab_.low_offset);
        value_ = 0, digits_ = 0;
        if (field_ == Field::s) {
            take_s(v);
            least_pair_ = v < vocab_.joint_skips() ? vocab_.joint_pairs() : 0;  // else it would be joint
            field_ = Field::lr;
            return;
        }
        take_pair(v);
    }

    void fill(uint64_t* mask) const override {
        switch (field_) {
            case Field::s:
                if (digits_ == 0 && grid_full()) return;
                allow_number(mask, 0, mesh_.positions().size());
                if (digits_ == 0) fill_joint(mask);
                return;
            case Field::lr: return allow_number(mask, least_pair_, pairs_);
            case Field::t: return fill_t(mask);
        }
    }

    bool at_boundary() const override { return field_ == Field::s && digits_ == 0; }

    size_t max_split_tokens() const override {
        // s is below the vertex count n and the pair below (n + 1) * n; t takes at most 3 tokens.
        auto digits = [&](uint64_t n) {
            size_t k = 1;
            for (n /= vocab_.digit_base; n > 0; n /= vocab_.digit_base) ++k;
            return k;
        };
        const uint64_t n = mesh_.positions().size();
        return digits(n) + digits((n + 1) * n) + 3;
    }

    bool bulk(const std::vector<Token>& tokens, size_t from, size_t max_tokens) override {
        for (size_t i = from; i < tokens.size(); ++i) {
            if (tokens[i] == vocab_.eos) return at_boundary() && i + 1 == tokens.size();
            if (at_boundary() && !split_fits(i, max_tokens)) return false;
            if (check(tokens[i]) != DecodeError::none) return false;
            advance(tokens[i]);
        }
        return false;
    }

private:
    enum class Field { s, lr, t };

    // ---- s and the pair -------------------------------------------------------------------------
    void take_s(uint64_t v) {
        s_ = skips_ ? compact::vertex_of_skip(previous_, v, mesh_.positions().size()) : uint32_t(v);
        compact::canonical_ring(mesh_, s_, ring_, ring_boundary_);
        pairs_ = compact::pair_count(ring_.size(), ring_boundary_);
    }

    void take_pair(uint64_t v) {
        size_t a = 0, b = 0;
        compact::pair_places(vocab_, ring_.size(), ring_boundary_, v, a, b);
        l_ = a < ring_.size() ? ring_[a] : kNil;
        r_ = b < ring_.size() ? ring_[b] : kNil;
        const GridPoint* lp = l_ != kNil ? &mesh_.positions()[l_] : nullptr;
        const GridPoint* rp = r_ != kNil ? &mesh_.positions()[r_] : nullptr;
        anchor_ = compact::anchor(mesh_.positions()[s_], lp, rp);
        field_ = Field::t;
    }

    // The pairs of the vertex `skip` names (layout 3's joint tokens are looked up by skip before
    // the vertex's ring is walked): from a cache of each vertex's ring places, filled on first use
    // and renewed by each split for the vertices whose ring it changes (s, l and r) and for t, while
    // their faces are still in the cache (most are soon among the next splits' skips).
    uint64_t pairs_at_skip(uint64_t skip) const {
        return pairs_of(compact::vertex_of_skip(previous_, skip, mesh_.positions().size()));
    }
    uint32_t places_of(uint32_t v) const {
        if (places_[v] == 0) places_[v] = mesh_.ring_places(v);
        return places_[v];
    }
    uint64_t pairs_of(uint32_t v) const {
        const uint64_t m = places_of(v);
        return m * (m - 1);
    }
    void ring_changed(uint32_t v) {
        if (v != kNil) places_[v] = mesh_.ring_places(v);
    }

    DecodeError check_joint(uint32_t i) const {
        const uint64_t skip = i / vocab_.joint_pairs(), pair = i % vocab_.joint_pairs();
        if (skip >= mesh_.positions().size()) return DecodeError::s_not_vertex;
        return pair < pairs_at_skip(skip) ? DecodeError::none : DecodeError::lr_not_pair;
    }
    // A short skip is written alone only when its vertex has a pair the joint tokens do not hold.
    bool separate_skip_ok(uint64_t skip) const {
        return skip >= vocab_.joint_skips() || pairs_at_skip(skip) > vocab_.joint_pairs();
    }
    // The joint tokens of the next joint_skips() vertices: skip k's pairs below joint_pairs() are
    // the lane of bits from k * joint_pairs(), gathered a mask word at a time (short unaligned
    // ranges bit by bit cost more than the rest of the vsplit's masks); and the low digits
    // k < joint_skips() whose every pair has a joint token cleared.
    void fill_joint(uint64_t* mask) const {
        if (!vocab_.joint_count()) return;  // layouts 1 and 2
        const uint64_t n = mesh_.positions().size(), skips = std::min<uint64_t>(vocab_.joint_skips(), n);
        const uint32_t side = vocab_.joint_pairs();
        uint64_t alone = 0;  // bit k: skip k may be written as a number (its vertex has more pairs)
        {
            MaskWriter lanes(mask, vocab_.joint_offset());
            uint32_t v = compact::vertex_of_skip(previous_, 0, n);  // then one up per skip (no division)
            for (uint64_t k = 0; k < skips; ++k, v = v + 1 == n ? 0 : v + 1) {
                const uint32_t m = std::min<uint32_t>(places_of(v), kLanes - 1);
                alone |= uint64_t(lane_alone_[m]) << k;
                lanes.push(lane_bits_[m], side);
            }
        }
        const uint64_t written = skips >= 64 ? ~uint64_t(0) : (uint64_t(1) << skips) - 1;
        and_not_word(mask, vocab_.low_offset, written & ~alone);
    }
    // By a vertex's ring places m (m * (m - 1) pairs): its lane of joint tokens, min(pairs,
    // joint_pairs()) bits, and whether it has pairs beyond them. The last entry stands for any m
    // that large (joint_pairs() is at most 64, below 9 * 8 pairs).
    static constexpr uint32_t kLanes = 10;
    uint64_t lane_bits_[kLanes] = {};
    bool lane_alone_[kLanes] = {};
    // Clears the set bits of `bits` (one word) shifted to start at bit `at`.
    static void and_not_word(uint64_t* mask, size_t at, uint64_t bits) {
        const size_t w = at >> 6, off = at & 63;
        mask[w] &= ~(bits << off);
        if (off && (bits >> (64 - off))) mask[w + 1] &= ~(bits >> (64 - off));
    }

    // ---- occupancy as bits -------------------------------------------------------------------
    // Up to 256 bins the offsets' mask reads a bit per cell: each (x, y) column is a row of words
    // (at most 2 MiB a decoder); above, it looks the columns up in the occupancy index. A box near
    // a surface has a vertex in few of its rows, and a block's first row rarely has one: they are
    // found in two summaries, each at least 8 times smaller, by the (at most 16) chunks of z that
    // hold a vertex. For each plane x and chunk, the rows y with a vertex in it, as bits like a
    // row's (for the offsets); and for each row, its chunks with a vertex, a bit each (the blocks).
    static constexpr uint32_t kDenseBins = 256;
    const uint64_t* row(int32_t x, int32_t y) const {
        return dense_.data() + (size_t(x) * vocab_.bins + size_t(y)) * row_words_;
    }
    const uint64_t* rows_with(int32_t x, uint32_t chunk) const {
        return chunk_rows_.data() + (size_t(x) * chunk_count_ + chunk) * row_words_;
    }
    // The rows y0 .. y0 + ny - 1 of plane x that may have a vertex in z0 .. z0 + nz - 1 (a bit each).
    uint64_t rows_near(int32_t x, int32_t y0, int32_t ny, int32_t z0, int32_t nz) const {
        uint64_t ys = 0;
        for (uint32_t k = uint32_t(z0) >> chunk_shift_; k <= uint32_t(z0 + nz - 1) >> chunk_shift_; ++k)
            ys |= row_bits(rows_with(x, k), y0, ny);
        return ys;
    }
    // The bits of the chunks that cells z0 .. z0 + n - 1 (n > 0) fall in; only with summaries.
    uint32_t chunks_of(int32_t z0, int32_t n) const {
        const uint32_t lo = uint32_t(z0) >> chunk_shift_, hi = uint32_t(z0 + n - 1) >> chunk_shift_;
        return ((2u << hi) - 1) & ~((1u << lo) - 1);
    }
    // Whether a vertex is at p (on the grid): a bit, or the mesh's position index above kDenseBins.
    bool taken(const GridPoint& p) const {
        if (dense_.empty()) return mesh_.find(p) != kNil;
        return (row(p[0], p[1])[p[2] >> 6] >> (p[2] & 63)) & 1;
    }
    void occupy(const GridPoint& p) {
        if (dense_.empty()) return;
        row_chunks_[size_t(p[0]) * vocab_.bins + p[1]] |= uint16_t(1u << (p[2] >> chunk_shift_));
        uint64_t* r = dense_.data() + (size_t(p[0]) * vocab_.bins + p[1]) * row_words_;
        r[p[2] >> 6] |= uint64_t(1) << (p[2] & 63);
        uint64_t* c = chunk_rows_.data() + (size_t(p[0]) * chunk_count_ + (p[2] >> chunk_shift_)) * row_words_;
        c[p[1] >> 6] |= uint64_t(1) << (p[1] & 63);
    }
    // Bits z0 .. z0 + n - 1 of a row (n at most 2 * 15 + 1, z0 + n at most bins). Word w + 1 is
    // read even when no bit of it is wanted: it is then the next row's, or dense_'s last word, spare.
    static uint64_t row_bits(const uint64_t* r, int32_t z0, int32_t n) {
        const int32_t w = z0 >> 6, off = z0 & 63;
        const uint64_t v = (r[w] >> off) | (r[w + 1] << 1 << (63 - off));
        return v & ((uint64_t(1) << n) - 1);
    }

    // ---- numbers -----------------------------------------------------------------------------
    // Whether digit token t extends the number read so far towards some value below n. A high digit
    // needs a value with at least one more digit, the least of which is its prefix q times the base.
    // Values are in [least, n), least below the base (so only a one-digit number can be below it).
    bool number_ok(Token t, uint64_t least, uint64_t n) const {
        const uint64_t base = vocab_.digit_base;
        if (vocab_.is_low(t)) {
            const uint64_t v = value_ * base + (t - vocab_.low_offset);
            return v >= least && v < n;
        }
        const uint64_t h = t - vocab_.high_offset;
        if (digits_ == 0 && h == 0) return false;  // no leading zero: one spelling per number
        return (value_ * base + h) * base < n;
    }

    void allow_number(uint64_t* mask, uint64_t least, uint64_t n) const {
        const uint64_t base = vocab_.digit_base, first = value_ * base;  // the low digits give first + d
        const uint64_t lo = least > first ? least - first : 0;
        if (n > first + lo) allow_range(mask, vocab_.low_offset + lo, vocab_.low_offset + std::min(base, n - first));
        if (n == 0) return;
        const uint64_t q_max = (n - 1) / base, h_min = digits_ == 0 ? 1 : 0;  // prefixes q with q * base < n
        if (q_max < first + h_min) return;
        allow_range(mask, vocab_.high_offset + h_min, vocab_.high_offset + std::min(base - 1, q_max - first) + 1);
    }

    // ---- t -----------------------------------------------------------------------------------
    // t is an offset from the anchor within `fine` cells per axis, or from the centre of a block
    // (anchor + side * c), or an escape to coordinates beyond `reach` cells of the anchor.
    using Centre = std::array<int32_t, 3>;
    struct Box {  // cells within a radius of a centre, clipped to the grid
        int32_t lo[3], hi[3];
        bool empty() const { return lo[0] > hi[0] || lo[1] > hi[1] || lo[2] > hi[2]; }
        int32_t span(int a) const { return hi[a] - lo[a] + 1; }
        bool has(int a, int32_t c) const { return c >= lo[a] && c <= hi[a]; }
    };
    Box box(const Centre& c, int32_t radius) const {
        Box b;
        for (int a = 0; a < 3; ++a)
            b.lo[a] = std::max(0, c[a] - radius), b.hi[a] = std::min(int32_t(vocab_.bins) - 1, c[a] + radius);
        return b;
    }
    int32_t side() const { return int32_t(2 * vocab_.delta_radius + 1); }
    int32_t fine() const { return int32_t(vocab_.delta_radius); }
    int32_t reach() const { return fine() + side() * int32_t(vocab_.coarse_radius); }
    Centre anchor() const { return {anchor_[0], anchor_[1], anchor_[2]}; }
    Centre block_centre(Token t) const {
        const Centre& step = block_steps_[t - vocab_.coarse_offset];
        return {anchor_[0] + step[0], anchor_[1] + step[1], anchor_[2] + step[2]};
    }
    uint32_t column_in(const Box& b, uint16_t x, uint16_t y) const {  // occupied cells of column (x, y) in b's z range
        uint32_t k = 0;
        for (uint16_t z : occupancy_.column(x, y)) k += b.has(2, z);
        return k;
    }

    // A free cell out of reach (of the box b) exists in plane x / column (x, y): the escape may go on.
    bool escape_x_ok(uint16_t x, const Box& b) const {
        const uint64_t cells = uint64_t(vocab_.bins) * vocab_.bins, taken = occupancy_.in_plane(x);
        const uint64_t in_box = b.has(0, x) ? uint64_t(b.span(1)) * b.span(2) : 0;
        if (taken + in_box < cells) return true;
        uint64_t taken_in_box = 0;
        if (in_box)
            for (int32_t y = b.lo[1]; y <= b.hi[1]; ++y) taken_in_box += column_in(b, x, uint16_t(y));
        return cells - in_box > taken - taken_in_box;
    }
    bool escape_y_ok(uint16_t x, uint16_t y, const Box& b) const {
        const uint64_t taken = occupancy_.in_column(x, y),
                       in_box = b.has(0, x) && b.has(1, y) ? uint64_t(b.span(2)) : 0;
        if (taken + in_box < vocab_.bins) return true;
        return vocab_.bins - in_box > taken - (in_box ? column_in(b, x, y) : 0);
    }
    // Some cell within `fine` of c is on the grid and free: the block's token may be followed by an offset.
    bool block_has_free(const Centre& c) const { return has_free(box(c, fine())); }
    bool has_free(const Box& b) const {
        if (b.empty()) return false;
        const int32_t n = b.span(2);
        for (int32_t x = b.lo[0]; x <= b.hi[0]; ++x)
            for (int32_t y = b.lo[1]; y <= b.hi[1]; ++y) {
                if (!dense_.empty() ? row_bits(row(x, y), b.lo[2], n) != (uint64_t(1) << n) - 1
                                    : column_in(b, uint16_t(x), uint16_t(y)) < uint32_t(n))
                    return true;
            }
        return false;
    }
    // The block tokens whose blocks have a free cell. A block's box is, on each axis, one of
    // 2 * coarse_radius + 1 spans around the anchor, clipped once here; blocks come in token order
    // (x, y, z of c, the centre skipped). Nearly always a box's first plane has more cells than
    // vertices, else its first row has no vertex in the box (by the row's summary); has_free()
    // looks cell by cell, from that row on.
    void allow_blocks(uint64_t* mask) const {
        Span spans[3][2 * kMaxCoarseRadius + 1];
        const int32_t radius = int32_t(vocab_.coarse_radius), last = int32_t(vocab_.bins) - 1, k_max = 2 * radius;
        for (int a = 0; a < 3; ++a)
            for (int32_t k = 0; k <= k_max; ++k) {
                const int32_t c = anchor_[a] + side() * (k - radius);
                spans[a][k] = {std::max(0, c - fine()), std::min(last, c + fine())};
            }
        uint32_t z_chunks[2 * kMaxCoarseRadius + 1];  // per z span: its chunks; 0 off the grid or without summaries
        for (int32_t k = 0; k <= k_max; ++k) {
            const Span& z = spans[2][k];
            z_chunks[k] = !dense_.empty() && z.lo <= z.hi ? chunks_of(z.lo, z.hi - z.lo + 1) : 0;
        }
        MaskWriter blocks(mask, vocab_.coarse_offset);
        for (int32_t kx = 0; kx <= k_max; ++kx) {
            const Span& sx = spans[0][kx];
            // A box's part of its first plane has more cells than the whole plane has vertices:
            // it has a free one. That settles most blocks without reading the grid.
            const uint64_t in_plane = sx.lo <= sx.hi ? occupancy_.in_plane(uint16_t(sx.lo)) : 0;
            for (int32_t ky = 0; ky <= k_max; ++ky) {
                const Span& sy = spans[1][ky];
                const bool on_grid = sx.lo <= sx.hi && sy.lo <= sy.hi, rows = on_grid && !dense_.empty();
                for (int32_t kz = 0; kz <= k_max; ++kz) {
                    if (kx == radius && ky == radius && kz == radius) continue;  // c = 0 has no token
                    const Span& sz = spans[2][kz];
                    const int32_t n = sz.hi - sz.lo + 1;
                    const bool free =
                        (on_grid && n > 0 && in_plane < uint64_t(sy.hi - sy.lo + 1) * uint64_t(n)) ||
                        (rows && z_chunks[kz] && !(row_chunks_[size_t(sx.lo) * vocab_.bins + size_t(sy.lo)] & z_chunks[kz])) ||
                        has_free(Box{{sx.lo, sy.lo, sz.lo}, {sx.hi, sy.hi, sz.hi}});
                    blocks.push(free, 1);
                }
            }
        }
    }
    struct Span {
        int32_t lo, hi;
    };
    static constexpr int32_t kMaxCoarseRadius = 7;  // Vocabulary::validate

    DecodeError check_t(Token t) const {
        if (!coarse_ && tk_ == 0 && vocab_.is_coarse(t)) {
            const Centre c = block_centre(t);
            if (box(c, fine()).empty()) return DecodeError::t_off_grid;
            return block_has_free(c) ? DecodeError::none : DecodeError::t_occupied;
        }
        if (tk_ == 0 && vocab_.is_delta(t)) {
            const Centre centre = coarse_ ? centre_ : anchor();
            const compact::GridOffset& d = delta_steps_[t - vocab_.delta_offset];
            GridPoint p;
            for (int a = 0; a < 3; ++a) {
                const int32_t c = centre[a] + d[a];
                if (c < 0 || c >= int32_t(vocab_.bins)) return DecodeError::t_off_grid;
                p[a] = uint16_t(c);
            }
            return taken(p) ? DecodeError::t_occupied : DecodeError::none;
        }
        if (coarse_ || !vocab_.is_coord(t)) return DecodeError::unexpected_token;
        const uint16_t c = vocab_.value(t);
        switch (tk_) {
            case 0: return escape_x_ok(c, box(anchor(), reach())) ? DecodeError::none : DecodeError::t_occupied;
            case 1:
                return escape_y_ok(pending_[0], c, box(anchor(), reach())) ? DecodeError::none : DecodeError::t_occupied;
            default: {
                const Box b = box(anchor(), reach());
                if (b.has(0, pending_[0]) && b.has(1, pending_[1]) && b.has(2, c)) return DecodeError::escape_in_reach;
                return taken({pending_[0], pending_[1], c}) ? DecodeError::t_occupied : DecodeError::none;
            }
        }
    }

    void advance_t(Token t) {
        GridPoint p;
        if (vocab_.is_coarse(t)) {
            centre_ = block_centre(t);
            coarse_ = true;
            return;
        }
        if (vocab_.is_delta(t)) {
            const Centre centre = coarse_ ? centre_ : anchor();
            const compact::GridOffset& d = delta_steps_[t - vocab_.delta_offset];
            for (int a = 0; a < 3; ++a) p[a] = uint16_t(centre[a] + d[a]);
        } else if (tk_ < 2) {
            pending_[tk_++] = vocab_.value(t);
            return;
        } else {
            p = {pending_[0], pending_[1], vocab_.value(t)};
        }
        SplitPhase::apply(s_, l_, r_, p);
        if (vocab_.joint_count()) {
            places_.resize(mesh_.positions().size(), 0);
            ring_changed(s_), ring_changed(l_), ring_changed(r_), ring_changed(uint32_t(places_.size() - 1));
        }
        occupy(p);
        previous_ = s_;
        field_ = Field::s;
        tk_ = 0;
        coarse_ = false;
        s_ = l_ = r_ = kNil;
    }

    // The offset token of d, which has one (within the radius).
    Token delta_token(int32_t dx, int32_t dy, int32_t dz) const {
        const int32_t r = fine(), n = side();
        return Token(vocab_.delta_offset + ((dx + r) * n + (dy + r)) * n + (dz + r));
    }

    // The offset tokens from `centre` whose cells are on the grid and free: each row of the box is
    // a run of consecutive tokens, allowed (all at once when the box is not clipped), then its
    // vertices forbidden. The cells near a surface are mostly free: the vertices are the few.
    void allow_offsets(uint64_t* mask, const Centre& centre) const {
        const Box b = box(centre, fine());
        if (b.empty()) return;
        const int32_t n = b.span(2), side = this->side();
        const bool whole = b.span(0) == side && b.span(1) == side && n == side;
        if (whole) allow_range(mask, vocab_.delta_offset, size_t(vocab_.delta_offset) + vocab_.delta_count());
        size_t plane = delta_token(b.lo[0] - centre[0], b.lo[1] - centre[1], b.lo[2] - centre[2]);
        for (int32_t x = b.lo[0]; x <= b.hi[0]; ++x, plane += size_t(side) * side) {
            if (!whole)
                for (int32_t y = 0; y < b.span(1); ++y) allow_range(mask, plane + size_t(y) * side, plane + size_t(y) * side + n);
            if (!dense_.empty()) {  // the rows with a vertex by the plane's summary, then their bits
                for (uint64_t ys = rows_near(x, b.lo[1], b.span(1), b.lo[2], n); ys; ys &= ys - 1) {
                    const int32_t dy = __builtin_ctzll(ys);
                    const size_t at = plane + size_t(dy) * side;  // the token of cell (x, b.lo[1] + dy, b.lo[2])
                    for (uint64_t taken = row_bits(row(x, b.lo[1] + dy), b.lo[2], n); taken; taken &= taken - 1)
                        forbid(mask, Token(at + size_t(__builtin_ctzll(taken))));
                }
                continue;
            }
            for (uint16_t y : occupancy_.ys(uint16_t(x))) {  // the index: the columns present in the plane
                if (!b.has(1, y)) continue;
                const size_t at = plane + size_t(y - b.lo[1]) * side;
                for (uint16_t z : occupancy_.column(uint16_t(x), y))
                    if (b.has(2, z)) forbid(mask, Token(at + size_t(z - b.lo[2])));
            }
        }
    }

    void fill_t(uint64_t* mask) const {
        if (coarse_) return allow_offsets(mask, centre_);
        const Box reach_box = box(anchor(), reach());
        if (tk_ == 0) {
            allow_offsets(mask, anchor());
            allow_blocks(mask);
            // Escapes: a plane out of reach has a free cell unless it is full. While the whole mesh
            // and the box's part of a plane fit in a plane, no plane the box meets is full.
            allow_free_x(mask);
            const uint64_t cells = uint64_t(vocab_.bins) * vocab_.bins,
                           in_box = uint64_t(reach_box.span(1)) * reach_box.span(2);
            if (mesh_.positions().size() + in_box < cells) return;
            for (int32_t x = reach_box.lo[0]; x <= reach_box.hi[0]; ++x)
                if (!escape_x_ok(uint16_t(x), reach_box)) forbid(mask, vocab_.coord(uint16_t(x)));
            return;
        }
        if (tk_ == 1) {  // likewise a column out of reach unless it is full
            const uint16_t x = pending_[0];
            allow_free_y(mask, x);
            if (reach_box.has(0, x))
                for (int32_t y = reach_box.lo[1]; y <= reach_box.hi[1]; ++y)
                    if (!escape_y_ok(x, uint16_t(y), reach_box)) forbid(mask, vocab_.coord(uint16_t(y)));
            return;
        }
        allow_free_z(mask, pending_[0], pending_[1]);
        if (reach_box.has(0, pending_[0]) && reach_box.has(1, pending_[1]))
            for (int32_t z = reach_box.lo[2]; z <= reach_box.hi[2]; ++z) forbid(mask, vocab_.coord(uint16_t(z)));
    }

    std::vector<compact::GridOffset> delta_steps_;  // by offset token index
    std::vector<Centre> block_steps_;              // by block token index
    const bool skips_ = compact::writes_skips(vocab_);
    uint32_t previous_ = compact::kNoPrevious;  // the last split's s, for the next skip
    Field field_ = Field::s;
    uint64_t value_ = 0;          // the digits of the number being read, so far
    int digits_ = 0;              // how many
    std::vector<uint32_t> ring_;  // s's neighbours from the canonical start
    bool ring_boundary_ = false;
    uint64_t pairs_ = 0;       // how many (l, r) numbers s's ring has
    uint64_t least_pair_ = 0;  // the least pair number allowed after a separate skip
    mutable std::vector<uint32_t> places_;  // each vertex's ring places (0: not known), for layout 3
    uint32_t s_ = kNil, l_ = kNil, r_ = kNil;
    GridPoint anchor_{};
    bool coarse_ = false;          // a block token was read: the offset within it comes next
    Centre centre_{};              // that block's centre
    std::vector<uint64_t> dense_;       // a bit per cell, up to kDenseBins
    std::vector<uint64_t> chunk_rows_;  // its summaries: by plane x and chunk of z,
    std::vector<uint16_t> row_chunks_;  // and by row
    uint32_t chunk_shift_ = 0, chunk_count_ = 0;  // a chunk is 2^chunk_shift_ cells of z
    uint32_t row_words_ = 0;
    uint16_t pending_[2] = {};  // t's escape coordinates so far
    int tk_ = 0;                // how many
};

}  // namespace

std::unique_ptr<SplitPhase> make_compact_splits(const Vocabulary& vocab, const QuantizedMesh& base,
                                                GridOccupancy occupancy) {
    return std::make_unique<CompactSplits>(vocab, base, std::move(occupancy));
}

}  // namespace pmtok
