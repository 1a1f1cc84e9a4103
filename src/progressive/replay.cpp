#include "progressive/replay.hpp"

#include <algorithm>

namespace pmtok {

void CornerLists::reserve(size_t vertices, size_t corners) {
    spans_.reserve(vertices);
    pool_.reserve(std::max(vertices << kMinLogCapacity, corners + corners / 2));
}

uint32_t CornerLists::allocate(uint32_t log_capacity) {
    std::vector<uint32_t>& free = free_[log_capacity];
    if (!free.empty()) {
        const uint32_t begin = free.back();
        free.pop_back();
        return begin;
    }
    const uint32_t begin = uint32_t(pool_.size());
    pool_.resize(pool_.size() + (size_t(1) << log_capacity));
    return begin;
}

void CornerLists::pop_vertex() {
    release(spans_.back());
    spans_.pop_back();
}

void CornerLists::grow(Span& span) {
    const uint32_t moved = allocate(span.log_capacity + 1);  // may reallocate pool_: indices only
    std::copy_n(pool_.begin() + span.begin, span.size, pool_.begin() + moved);
    release(span);
    span.begin = moved;
    ++span.log_capacity;
}

void CornerLists::remove(uint32_t v, uint32_t corner) {
    Span& span = spans_[v];
    uint32_t* block = pool_.data() + span.begin;
    *std::find(block, block + span.size, corner) = block[span.size - 1];
    --span.size;
}

ReplayMesh::ReplayMesh(const QuantizedMesh& base) : positions_(base.positions), index_(base.positions.size()) {
    for (uint32_t v = 0; v < positions_.size(); ++v) index_.insert(pack(positions_[v]), v);
    corners_.reserve(positions_.size(), 3 * base.faces.size());
    for (size_t v = 0; v < positions_.size(); ++v) corners_.add_vertex();
    faces_.reserve(base.faces.size());
    for (const Triangle& f : base.faces) add_face(f);
}

void ReplayMesh::reserve(size_t vertices, size_t faces) {
    reserve_huge(positions_, vertices);
    corners_.reserve(vertices, 3 * faces);
    index_.reserve(vertices);
    reserve_huge(faces_, faces);
    undo_.reserve(undo_.size() + (vertices > positions_.size() ? vertices - positions_.size() : 0));  // one per split
}

void ReplayMesh::add_face(const Triangle& f) {
    const uint32_t id = uint32_t(faces_.size());
    faces_.push_back(f);
    for (uint32_t i = 0; i < 3; ++i) corners_.push(f[i], 3 * id + i);
}

void ReplayMesh::wedges(uint32_t v, std::vector<Wedge>& out) const {
    if (&out == &scratch_) {
        if (scratch_vertex_ == v) {  // ring(s) then apply(s): the decoder's common case
            for (Wedge& w : out) w.kept = false;
            return;
        }
        scratch_vertex_ = v;
    }
    static constexpr uint8_t kNext[3] = {1, 2, 0}, kPrev[3] = {2, 0, 1};
    out.resize(corners_.size(v));
    const uint32_t* c = corners_.begin(v);
    for (Wedge& w : out) {
        const Triangle& t = faces_[*c / 3];
        const uint32_t i = *c % 3;
        w = {t[kPrev[i]], t[kNext[i]], *c++, false};
    }
}

namespace {

// The wedge whose `a` is x, or nullptr. Rings are short; a linear scan beats any index.
template <typename W>
W* wedge_from(std::vector<W>& ws, uint32_t x) {
    for (W& w : ws)
        if (w.a == x) return &w;
    return nullptr;
}
template <typename W>
const W* wedge_from(const std::vector<W>& ws, uint32_t x) {
    for (const W& w : ws)
        if (w.a == x) return &w;
    return nullptr;
}

template <typename W>
bool has_b(const std::vector<W>& ws, uint32_t x) {
    for (const W& w : ws)
        if (w.b == x) return true;
    return false;
}

// In a manifold ring, the first boundary neighbour is the one that starts a wedge but ends none.
template <typename W>
uint32_t first_boundary(const std::vector<W>& ws) {
    for (const W& w : ws)
        if (!has_b(ws, w.a)) return w.a;
    return ReplayMesh::kNil;
}

}  // namespace

uint32_t ReplayMesh::ring_places(uint32_t v) const {
    // In a manifold fan each inner neighbour starts one wedge (a, v, b) and ends one; at a border the
    // first neighbour only starts one and the last only ends one. So the XOR of every wedge's a and b
    // is zero exactly when v is inside: one pass instead of a search per wedge.
    static constexpr uint8_t kNext[3] = {1, 2, 0}, kPrev[3] = {2, 0, 1};
    const uint32_t* corners = corners_.begin(v);
    const uint32_t n = corners_.size(v);
    uint32_t ends = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const Triangle& f = faces_[corners[i] / 3];
        ends ^= f[kPrev[corners[i] % 3]] ^ f[kNext[corners[i] % 3]];
    }
    return ends == 0 ? n : n + 2;
}

void ReplayMesh::ring(uint32_t v, std::vector<uint32_t>& out, bool& boundary) const {
    wedges(v, scratch_);
    out.clear();
    uint32_t ends = 0;  // zero exactly for an inner vertex (ring_places), which needs no border search
    for (const Wedge& w : scratch_) ends ^= w.a ^ w.b;
    const uint32_t first = ends == 0 ? kNil : first_boundary(scratch_);
    boundary = first != kNil;
    uint32_t cur = boundary ? first : scratch_.front().a;
    for (size_t step = 0; step <= scratch_.size(); ++step) {
        out.push_back(cur);
        const Wedge* w = wedge_from(scratch_, cur);
        if (!w) break;  // the last boundary neighbour
        cur = w->b;
        if (!boundary && cur == out.front()) break;
    }
}

SplitError ReplayMesh::check(uint32_t s, uint32_t l, uint32_t r, const GridPoint& t) const {
    if (s >= positions_.size()) return SplitError::s_not_vertex;
    if (l == kNil && r == kNil) return SplitError::both_nil;
    if (l == r) return SplitError::l_equals_r;
    wedges(s, scratch_);
    auto is_neighbor = [&](uint32_t x) { return wedge_from(scratch_, x) || has_b(scratch_, x); };
    if (l != kNil && !is_neighbor(l)) return SplitError::l_not_neighbor;
    if (r != kNil && !is_neighbor(r)) return SplitError::r_not_neighbor;
    if ((l == kNil || r == kNil) && first_boundary(scratch_) == kNil) return SplitError::nil_at_interior;
    if (find(t) != kNil) return SplitError::t_occupied;
    return SplitError::none;
}

ReplayMesh::SplitIds ReplayMesh::resolve(const VSplit& split, SplitIds known) const {
    if (known.s == kNil) known.s = find(split.s);
    if (split.has_l && known.l == kNil) known.l = find(split.l);
    if (split.has_r && known.r == kNil) known.r = find(split.r);
    return known;
}

namespace {

// The error of a split that names a position without a vertex, or none.
SplitError unknown_position(const VSplit& split, uint32_t s, uint32_t l, uint32_t r) {
    if (s == ReplayMesh::kNil) return SplitError::s_not_vertex;
    if (split.has_l && l == ReplayMesh::kNil) return SplitError::l_not_neighbor;
    if (split.has_r && r == ReplayMesh::kNil) return SplitError::r_not_neighbor;
    return SplitError::none;
}

}  // namespace

SplitError ReplayMesh::check(const VSplit& split) const {
    const SplitIds ids = resolve(split, SplitIds{});
    const SplitError e = unknown_position(split, ids.s, ids.l, ids.r);
    return e != SplitError::none ? e : check(ids.s, ids.l, ids.r, split.t);
}

SplitError ReplayMesh::apply(const VSplit& split) { return apply(split, SplitIds{}); }

SplitError ReplayMesh::apply(const VSplit& split, SplitIds known) {
    const SplitIds ids = resolve(split, known);
    SplitError e = unknown_position(split, ids.s, ids.l, ids.r);
    if (e == SplitError::none) e = check(ids.s, ids.l, ids.r, split.t);
    if (e == SplitError::none) apply(ids.s, ids.l, ids.r, split.t);
    return e;
}

size_t ReplayMesh::apply(const VSplit* splits, size_t n) {
    // Consecutive splits touch unrelated memory, and each one's reads form a chain: hash slots,
    // corner spans, blocks, faces. Each link is prefetched kStep splits before the next needs it.
    // A position found stays that vertex, so ids resolved ahead are final; those not yet created
    // by an earlier split stay kNil and are looked up again when applied.
    // A mesh that fits in L2 (some 16k vertices) stays cached: prefetching would only cost.
    const bool prefetch = positions_.size() + n > (size_t(1) << 14);
    constexpr size_t kStep = 4, kRing = 16;  // an id lives from 3 * kStep ahead until applied
    SplitIds ahead[kRing];
    for (size_t k = 0; k < n; ++k) {
        if (prefetch) {
            if (k + 4 * kStep < n) prefetch_slots(splits[k + 4 * kStep]);
            if (k + 3 * kStep < n) {
                SplitIds& ids = ahead[(k + 3 * kStep) % kRing];
                ids = resolve(splits[k + 3 * kStep], SplitIds{});
                prefetch_star(ids, 1);
            }
            if (k + 2 * kStep < n) prefetch_star(ahead[(k + 2 * kStep) % kRing], 2);
            if (k + kStep < n) prefetch_star(ahead[(k + kStep) % kRing], 3);
        }
        if (apply(splits[k], ahead[k % kRing]) != SplitError::none) return k;
    }
    return n;
}

void ReplayMesh::prefetch_slots(const VSplit& split) const {
    index_.prefetch(pack(split.s));
    if (split.has_l) index_.prefetch(pack(split.l));
    if (split.has_r) index_.prefetch(pack(split.r));
    index_.prefetch(pack(split.t));
}

void ReplayMesh::prefetch_star(SplitIds ids, int depth) const {
    if (depth == 3) {
        if (ids.s != kNil)
            for (const uint32_t* c = corners_.begin(ids.s); c != corners_.end(ids.s); ++c)
                __builtin_prefetch(&faces_[*c / 3]);
        return;
    }
    for (uint32_t v : {ids.s, ids.l, ids.r}) {
        if (v == kNil) continue;
        if (depth == 1) corners_.prefetch_span(v);
        else corners_.prefetch_block(v);
    }
}

void ReplayMesh::apply(uint32_t s, uint32_t l, uint32_t r, const GridPoint& t) {
    const uint32_t tv = uint32_t(positions_.size());
    positions_.push_back(t);
    index_.insert(pack(t), tv);
    corners_.add_vertex();
    wedges(s, scratch_);
    scratch_vertex_ = kNil;  // the faces are about to change

    // Walk s's ring from l to r (nil = the boundary gap). Faces met stay with s; the rest move to t.
    // Only a boundary walk needs the first boundary neighbour (an O(degree^2) search): find it lazily.
    uint32_t cur = (l == kNil) ? first_boundary(scratch_) : l;
    for (size_t step = 0; step <= scratch_.size() && cur != r; ++step) {
        Wedge* w = wedge_from(scratch_, cur);
        if (!w) {  // reached the last boundary neighbour: the gap
            if (r == kNil) break;
            cur = first_boundary(scratch_);
            continue;
        }
        w->kept = true;
        cur = w->b;
    }
    corners_.clear(s);  // refilled in place from scratch_
    for (const Wedge& w : scratch_) {
        if (!w.kept) faces_[w.corner / 3][w.corner % 3] = tv;
        corners_.push(w.kept ? s : tv, w.corner);
    }
    uint8_t added = 0;
    if (l != kNil) add_face({tv, s, l}), ++added;
    if (r != kNil) add_face({s, tv, r}), ++added;
    undo_.push_back({s, added});
}

void ReplayMesh::last_moved_corners(std::vector<uint32_t>& out) const {
    out.clear();
    const uint32_t tv = uint32_t(positions_.size() - 1);
    // t's corners, except those of the faces the split added (the last ones).
    const uint32_t added_from = uint32_t(3 * (faces_.size() - undo_.back().added_faces));
    for (const uint32_t* c = corners_.begin(tv); c != corners_.end(tv); ++c)
        if (*c < added_from) out.push_back(*c);
}

void ReplayMesh::undo() {
    scratch_vertex_ = kNil;
    last_moved_corners(moved_);  // copied out: a push to s may move the pool under t's list
    const Undo u = undo_.back();
    undo_.pop_back();
    const uint32_t tv = uint32_t(positions_.size() - 1);
    for (uint32_t c : moved_) {
        faces_[c / 3][c % 3] = u.s;
        corners_.push(u.s, c);
    }
    for (uint8_t i = 0; i < u.added_faces; ++i) {
        const uint32_t f = uint32_t(faces_.size() - 1);
        for (uint32_t c = 0; c < 3; ++c)
            if (faces_[f][c] != tv) corners_.remove(faces_[f][c], 3 * f + c);
        faces_.pop_back();
    }
    corners_.pop_vertex();
    index_.erase(pack(positions_.back()));
    positions_.pop_back();
}

bool ReplayMesh::vertex_is_manifold(uint32_t v) const {
    wedges(v, scratch_);
    if (scratch_.empty()) return false;
    // Each neighbour starts at most one wedge and ends at most one (else an edge has two faces on
    // one side: non-manifold or inconsistently oriented); then the wedges must chain into one fan.
    size_t starts_without_end = 0;
    for (size_t i = 0; i < scratch_.size(); ++i) {
        const Wedge& w = scratch_[i];
        if (w.a == v || w.b == v || w.a == w.b) return false;
        for (size_t j = 0; j < i; ++j)
            if (scratch_[j].a == w.a || scratch_[j].b == w.b) return false;
        starts_without_end += !has_b(scratch_, w.a);
    }
    if (starts_without_end > 1) return false;
    const uint32_t first = first_boundary(scratch_);
    uint32_t cur = first != kNil ? first : scratch_.front().a;
    size_t walked = 0;
    for (const Wedge* w; (w = wedge_from(scratch_, cur)) && walked <= scratch_.size();) {
        ++walked;
        cur = w->b;
        if (first == kNil && cur == scratch_.front().a) break;
    }
    return walked == scratch_.size();
}

bool ReplayMesh::last_split_is_manifold() const {
    if (undo_.empty()) return true;
    const uint32_t t = uint32_t(positions_.size() - 1), s = undo_.back().s;
    std::vector<uint32_t> around, ring_t;
    bool boundary;
    ring(s, around, boundary);
    ring(t, ring_t, boundary);
    around.insert(around.end(), ring_t.begin(), ring_t.end());
    around.push_back(s);
    around.push_back(t);
    for (uint32_t v : around)
        if (!vertex_is_manifold(v)) return false;
    return true;
}

}  // namespace pmtok
