#include "progressive/replay.hpp"

#include <algorithm>

namespace pmtok {

ReplayMesh::ReplayMesh(const QuantizedMesh& base)
    : bins_(base.bins), positions_(base.positions), incident_(base.positions.size()), index_(base.positions.size()) {
    for (uint32_t v = 0; v < positions_.size(); ++v) index_.insert(pack(positions_[v]), v);
    faces_.reserve(base.faces.size());
    for (const Triangle& f : base.faces) add_face(f);
}

void ReplayMesh::add_face(const Triangle& f) {
    const uint32_t id = uint32_t(faces_.size());
    faces_.push_back(f);
    for (uint32_t v : f) incident_[v].push_back(id);
}

void ReplayMesh::remove_incidence(uint32_t v, uint32_t face) {
    auto& list = incident_[v];
    auto it = std::find(list.begin(), list.end(), face);
    *it = list.back();
    list.pop_back();
}

void ReplayMesh::wedges(uint32_t v, std::vector<Wedge>& out) const {
    out.clear();
    for (uint32_t f : incident_[v]) {
        const Triangle& t = faces_[f];
        const int c = t[0] == v ? 0 : (t[1] == v ? 1 : 2);
        out.push_back({t[(c + 2) % 3], t[(c + 1) % 3], f});
    }
}

namespace {

// The wedge whose `a` is x, or nullptr. Rings are short; a linear scan beats any index.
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

SplitError ReplayMesh::check(const VSplit& split) const {
    const uint32_t s = find(split.s);
    if (s == kNil) return SplitError::s_not_vertex;
    uint32_t l = kNil, r = kNil;
    if (split.has_l && (l = find(split.l)) == kNil) return SplitError::l_not_neighbor;
    if (split.has_r && (r = find(split.r)) == kNil) return SplitError::r_not_neighbor;
    return check(s, l, r, split.t);
}

void ReplayMesh::apply(uint32_t s, uint32_t l, uint32_t r, const GridPoint& t) {
    const uint32_t tv = uint32_t(positions_.size());
    positions_.push_back(t);
    index_.insert(pack(t), tv);
    incident_.emplace_back();
    wedges(s, scratch_);

    // Walk s's ring from l to r (nil = the boundary gap). Faces met stay with s; the rest move to t.
    std::vector<uint32_t>& keep = incident_[s];
    keep.clear();
    const uint32_t first = first_boundary(scratch_);
    uint32_t cur = (l == kNil) ? first : l;
    for (size_t step = 0; step <= scratch_.size() && cur != r; ++step) {
        const Wedge* w = wedge_from(scratch_, cur);
        if (!w) {  // reached the last boundary neighbour: the gap
            if (r == kNil) break;
            cur = first;
            continue;
        }
        keep.push_back(w->face);
        cur = w->b;
    }
    std::vector<uint32_t>& moved = incident_[tv];
    for (const Wedge& w : scratch_) {
        if (std::find(keep.begin(), keep.end(), w.face) != keep.end()) continue;
        Triangle& f = faces_[w.face];
        for (uint32_t& x : f)
            if (x == s) x = tv;
        moved.push_back(w.face);
    }
    uint8_t added = 0;
    if (l != kNil) add_face({tv, s, l}), ++added;
    if (r != kNil) add_face({s, tv, r}), ++added;
    undo_.push_back({s, added});
}

void ReplayMesh::undo() {
    const Undo u = undo_.back();
    undo_.pop_back();
    const uint32_t tv = uint32_t(positions_.size() - 1);
    for (uint8_t i = 0; i < u.added_faces; ++i) {
        const uint32_t f = uint32_t(faces_.size() - 1);
        for (uint32_t v : faces_[f])
            if (v != tv) remove_incidence(v, f);
        faces_.pop_back();
    }
    auto& mine = incident_[tv];
    for (uint32_t f : mine) {
        if (f >= faces_.size()) continue;  // one of the faces just removed
        for (uint32_t& x : faces_[f])
            if (x == tv) x = u.s;
        incident_[u.s].push_back(f);
    }
    incident_.pop_back();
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
