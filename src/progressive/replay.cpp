#include "progressive/replay.hpp"

#include <algorithm>

namespace pmtok {

ReplayMesh::ReplayMesh(const QuantizedMesh& base)
    : positions_(base.positions), first_corner_(base.positions.size(), kNil),
      index_(base.positions.size()) {
    for (uint32_t v = 0; v < positions_.size(); ++v) index_.insert(pack(positions_[v]), v);
    faces_.reserve(base.faces.size());
    next_corner_.reserve(3 * base.faces.size());
    for (const Triangle& f : base.faces) add_face(f);
}

void ReplayMesh::reserve(size_t vertices, size_t faces) {
    positions_.reserve(vertices);
    first_corner_.reserve(vertices);
    index_.reserve(vertices);
    faces_.reserve(faces);
    next_corner_.reserve(3 * faces);
    undo_.reserve(vertices > positions_.size() ? vertices - positions_.size() : 0);
}

void ReplayMesh::add_face(const Triangle& f) {
    const uint32_t id = uint32_t(faces_.size());
    faces_.push_back(f);
    next_corner_.resize(next_corner_.size() + 3);
    for (uint32_t i = 0; i < 3; ++i) link(3 * id + i, f[i]);
}

void ReplayMesh::unlink(uint32_t corner, uint32_t v) {
    uint32_t* at = &first_corner_[v];
    while (*at != corner) at = &next_corner_[*at];
    *at = next_corner_[corner];
}

void ReplayMesh::wedges(uint32_t v, std::vector<Wedge>& out) const {
    if (&out == &scratch_) {
        if (scratch_vertex_ == v) {  // ring(s) then apply(s): the decoder's common case
            for (Wedge& w : out) w.kept = false;
            return;
        }
        scratch_vertex_ = v;
    }
    out.clear();
    for (uint32_t c = first_corner_[v]; c != kNil; c = next_corner_[c]) {
        const Triangle& t = faces_[c / 3];
        const uint32_t i = c % 3;
        out.push_back({t[(i + 2) % 3], t[(i + 1) % 3], c, false});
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

void ReplayMesh::ring(uint32_t v, std::vector<uint32_t>& out, bool& boundary) const {
    wedges(v, scratch_);
    out.clear();
    const uint32_t first = first_boundary(scratch_);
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

namespace {

struct SplitIds {
    uint32_t s, l, r;
    SplitError error;
};

// The vertex ids of a split's s, l and r, or the error that unknown positions make.
SplitIds resolve(const ReplayMesh& m, const VSplit& split) {
    SplitIds ids{m.find(split.s), ReplayMesh::kNil, ReplayMesh::kNil, SplitError::none};
    if (ids.s == ReplayMesh::kNil) ids.error = SplitError::s_not_vertex;
    else if (split.has_l && (ids.l = m.find(split.l)) == ReplayMesh::kNil) ids.error = SplitError::l_not_neighbor;
    else if (split.has_r && (ids.r = m.find(split.r)) == ReplayMesh::kNil) ids.error = SplitError::r_not_neighbor;
    return ids;
}

}  // namespace

SplitError ReplayMesh::check(const VSplit& split) const {
    const SplitIds ids = resolve(*this, split);
    return ids.error != SplitError::none ? ids.error : check(ids.s, ids.l, ids.r, split.t);
}

SplitError ReplayMesh::apply(const VSplit& split) {
    const SplitIds ids = resolve(*this, split);
    if (ids.error != SplitError::none) return ids.error;
    const SplitError e = check(ids.s, ids.l, ids.r, split.t);
    if (e == SplitError::none) apply(ids.s, ids.l, ids.r, split.t);
    return e;
}

void ReplayMesh::prefetch(const VSplit& split) const {
    index_.prefetch(pack(split.s));
    if (split.has_l) index_.prefetch(pack(split.l));
    if (split.has_r) index_.prefetch(pack(split.r));
    index_.prefetch(pack(split.t));
}

void ReplayMesh::apply(uint32_t s, uint32_t l, uint32_t r, const GridPoint& t) {
    const uint32_t tv = uint32_t(positions_.size());
    positions_.push_back(t);
    index_.insert(pack(t), tv);
    first_corner_.push_back(kNil);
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
    first_corner_[s] = kNil;
    for (const Wedge& w : scratch_) {
        if (w.kept) {
            link(w.corner, s);
        } else {
            faces_[w.corner / 3][w.corner % 3] = tv;
            link(w.corner, tv);
        }
    }
    uint8_t added = 0;
    if (l != kNil) add_face({tv, s, l}), ++added;
    if (r != kNil) add_face({s, tv, r}), ++added;
    undo_.push_back({s, added});
}

void ReplayMesh::undo() {
    scratch_vertex_ = kNil;
    const Undo u = undo_.back();
    undo_.pop_back();
    const uint32_t tv = uint32_t(positions_.size() - 1);
    // t's corners go back to s, except those of the faces the split added (the last ones).
    const uint32_t added_from = uint32_t(3 * (faces_.size() - u.added_faces));
    for (uint32_t c = first_corner_[tv], next; c != kNil; c = next) {
        next = next_corner_[c];  // read before link() overwrites it
        if (c >= added_from) continue;
        faces_[c / 3][c % 3] = u.s;
        link(c, u.s);
    }
    for (uint8_t i = 0; i < u.added_faces; ++i) {
        const uint32_t f = uint32_t(faces_.size() - 1);
        for (uint32_t c = 0; c < 3; ++c)
            if (faces_[f][c] != tv) unlink(3 * f + c, faces_[f][c]);
        faces_.pop_back();
        next_corner_.resize(next_corner_.size() - 3);
    }
    first_corner_.pop_back();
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
