#include "decoder/base_builder.hpp"

#include <algorithm>

namespace pmtok {

namespace {
inline uint64_t pair_key(uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; }
bool same_prefix(const GridPoint& a, const GridPoint& b, int known) {
    for (int i = 0; i < known; ++i)
        if (a[i] != b[i]) return false;
    return true;
}
}  // namespace

// Directed edges are unique, so an edge with a free direction has at most one face: that one check
// also keeps every edge to two faces.
bool BaseBuilder::edge_free(uint32_t a, uint32_t b) const {
    return a == kNil || b == kNil || !directed_edges_.find(pair_key(a, b));
}

bool BaseBuilder::corner_ok(const GridPoint face[3], int corner, Verdict* why) const {
    auto fail = [&](Verdict v) {
        if (why) *why = v;
        return false;
    };
    if (corner == 0) return true;
    for (int i = 0; i < corner; ++i)
        if (face[i] == face[corner]) return fail(Verdict::degenerate);
    const uint32_t v = vertex(face[corner]);
    if (corner == 1) return edge_free(vertex(face[0]), v) || fail(Verdict::edge_conflict);
    return (edge_free(vertex(face[1]), v) && edge_free(v, vertex(face[0]))) || fail(Verdict::edge_conflict);
}

uint64_t BaseBuilder::fresh(const GridPoint face[3], int corner, int known) const {
    const GridPoint& p = face[corner];
    uint64_t size = 1, existing = 0;
    for (int i = known; i < 3; ++i) size *= bins_;
    switch (known) {  // < 3: a whole position is judged by corner_ok, not counted
        case 0: existing = positions_.size(); break;
        case 1: existing = occupancy_.in_plane(p[0]); break;
        case 2: existing = occupancy_.in_column(p[0], p[1]); break;
    }
    // Earlier corners of this face that are new positions take theirs too.
    for (int i = 0; i < corner; ++i) existing += same_prefix(face[i], p, known) && vertex(face[i]) == kNil;
    return size - existing;
}

bool BaseBuilder::can_finish(GridPoint face[3], int corner, int known) const {
    if (known == 3) return corner_ok(face, corner, nullptr) && (corner == 2 || can_finish(face, corner + 1, 0));
    // A fresh position for this corner, and fresh ones for the corners after it.
    // (With known == 0 the two counts are one.)
    if (fresh(face, corner, 0) >= uint64_t(3 - corner) && (known == 0 || fresh(face, corner, known) > 0)) return true;
    for (uint32_t value = 0; value < bins_; ++value) {  // a crowded region: search it
        face[corner][known] = uint16_t(value);
        if (can_finish(face, corner, known + 1)) return true;
    }
    return false;
}

BaseBuilder::Verdict BaseBuilder::check(GridPoint face[3], int corner, int known, uint16_t value) const {
    face[corner][known] = value;
    if (strict_) {
        if (known + 1 < 3) return strict_can_finish(face, corner, known + 1) ? Verdict::ok : Verdict::blocked;
        Verdict why = Verdict::ok;
        if (!corner_ok(face, corner, &why)) return why;
        return strict_can_finish(face, corner, 3) ? Verdict::ok : Verdict::blocked;
    }
    if (known + 1 < 3) return can_finish(face, corner, known + 1) ? Verdict::ok : Verdict::blocked;
    Verdict why = Verdict::ok;
    if (!corner_ok(face, corner, &why)) return why;
    return corner == 2 || can_finish(face, corner + 1, 0) ? Verdict::ok : Verdict::blocked;
}

// ---- strict mode -----------------------------------------------------------------------------------

bool BaseBuilder::strict_face_ok(const GridPoint face[3]) const {
    uint32_t v[3];
    for (int i = 0; i < 3; ++i) v[i] = vertex(face[i]);
    for (int i = 0; i < 3; ++i) {
        const uint32_t next = v[(i + 1) % 3], prev = v[(i + 2) % 3];
        if (v[i] != kNil && !(next != kNil && has_edge(next, v[i])) && !(prev != kNil && has_edge(v[i], prev)))
            return false;
    }
    return true;
}

// The candidates for an existing vertex at a corner follow from the rule: at corner 1 after a
// vertex a, b = border_in(a) (sharing a's edge), or b = border_out(border_out(a)) with c =
// border_out(a); after a fresh a, any border vertex b (with c = border_in(b)). At corner 2,
// c = border_out(a) or border_in(b). A fresh position works at corner 0 (all three fresh), at corner 1
// (c fresh after a fresh a, c = border_out(a) after a vertex a) and at corner 2 when a and b are
// fresh or b -> a is an edge.
bool BaseBuilder::strict_fresh_route(const GridPoint face[3], int corner) const {
    const uint64_t free = fresh(face, corner, 0);  // fresh positions left for this corner and after
    if (corner == 0) return free >= 3;
    const uint32_t a = vertex(face[0]);
    if (corner == 1) return a == kNil ? free >= 2 : (free >= 1 && border_out(a) != kNil);
    const uint32_t b = vertex(face[1]);
    return free >= 1 && ((a == kNil && b == kNil) || (a != kNil && b != kNil && has_edge(b, a)));
}

bool BaseBuilder::strict_can_finish(GridPoint face[3], int corner, int known) const {
    if (known == 3) {
        if (!corner_ok(face, corner, nullptr)) return false;
        if (corner == 2) return strict_face_ok(face);
        // A vertex at corner 0 or 1 must still be completable; the recursion tries the candidates.
        return strict_can_finish(face, corner + 1, 0);
    }
    const GridPoint saved = face[corner];
    auto matches = [&](const GridPoint& p) {
        for (int i = 0; i < known; ++i)
            if (p[i] != saved[i]) return false;
        return true;
    };
    auto try_vertex = [&](uint32_t v) {
        if (v == kNil || !matches(positions_[v])) return false;
        face[corner] = positions_[v];
        const bool ok = strict_can_finish(face, corner, 3);
        face[corner] = saved;
        return ok;
    };
    if (fresh(face, corner, known) > 0 && strict_fresh_route(face, corner)) return true;
    const uint32_t a = vertex(face[0]);
    if (corner == 2) return try_vertex(border_out(a)) || try_vertex(border_in(vertex(face[1])));
    if (corner == 1 && a != kNil) return try_vertex(border_in(a)) || try_vertex(border_out(border_out(a)));
    // Corner 0, or corner 1 after a fresh a: any vertex on the border of M0 (rarely reached: only when
    // the region has no fresh position).
    for (uint32_t v = 0; v < positions_.size(); ++v)
        if (border_out(v) != kNil && try_vertex(v)) return true;
    return false;
}

BaseBuilder::Default BaseBuilder::verdict_default(GridPoint face[3], int corner, int known,
                                                  std::vector<uint16_t>& exceptions) const {
    if (known == 2) {
        // The positions of the column that are vertices or corners of this face are the exceptions;
        // the rest are fresh, and a fresh position's verdict depends only on how many fresh positions
        // there are (it has no edges and equals nothing), so one of them speaks for all.
        const GridPoint& p = face[corner];
        const std::vector<uint16_t>& zs = occupancy_.column(p[0], p[1]);
        exceptions.insert(exceptions.end(), zs.begin(), zs.end());
        for (int i = 0; i < corner; ++i)
            if (face[i][0] == p[0] && face[i][1] == p[1]) exceptions.push_back(face[i][2]);
        // The least z that is neither (the list may name a z twice: a corner that is a vertex).
        std::sort(exceptions.begin(), exceptions.end());
        uint32_t fresh_z = 0;
        for (uint16_t z : exceptions) fresh_z += z == fresh_z;
        if (fresh_z >= bins_) return Default::refused;  // no fresh position: the exceptions are all
        return check(face, corner, 2, uint16_t(fresh_z)) == Verdict::ok ? Default::ok : Default::refused;
    }
    // Values whose region keeps a fresh position are ok when the grid has enough for the corners
    // after this one. A region that is not listed as crowded has three or more positions free, so
    // one is left whatever the earlier corners took; that needs regions of more than two positions.
    if (fresh(face, corner, 0) < uint64_t(3 - corner)) return Default::each;
    if (strict_ && !strict_fresh_route(face, corner)) {
        if (corner < 2) return Default::each;
        // Only the two candidate vertices can end this face.
        for (uint32_t v : {border_out(vertex(face[0])), border_in(vertex(face[1]))}) {
            if (v == kNil) continue;
            const GridPoint& p = positions_[v];
            if (known == 0 || p[0] == face[corner][0]) exceptions.push_back(p[known]);
        }
        return Default::refused;
    }
    if (known == 0) {
        exceptions.insert(exceptions.end(), crowded_planes_.begin(), crowded_planes_.end());
        return Default::ok;
    }
    if (bins_ <= 2) return Default::each;
    for (const auto& [x, y] : crowded_columns_)
        if (x == face[corner][0]) exceptions.push_back(y);
    return Default::ok;
}

void BaseBuilder::add_face(const GridPoint face[3]) {
    Triangle f;
    for (int i = 0; i < 3; ++i) {
        const GridPoint& p = face[i];
        auto [id, fresh_vertex] = index_.insert(pack(p), uint32_t(positions_.size()));
        f[i] = *id;
        if (!fresh_vertex) continue;
        positions_.push_back(p);
        occupancy_.add(p);
        if (uint64_t(occupancy_.in_plane(p[0])) + 2 == uint64_t(bins_) * bins_) crowded_planes_.push_back(p[0]);
        if (occupancy_.in_column(p[0], p[1]) + 2 == bins_) crowded_columns_.push_back({p[0], p[1]});
    }
    for (int i = 0; i < 3; ++i) directed_edges_.insert(pair_key(f[i], f[(i + 1) % 3]), 1);
    faces_.push_back(f);
    if (!strict_) return;
    border_in_.resize(positions_.size(), kNil);
    border_out_.resize(positions_.size(), kNil);
    for (int i = 0; i < 3; ++i) {
        const uint32_t x = f[i], y = f[(i + 1) % 3];
        if (has_edge(y, x)) {  // x -> y closes the border edge y -> x
            if (border_out_[y] == x) border_out_[y] = kNil;
            if (border_in_[x] == y) border_in_[x] = kNil;
        } else {
            border_out_[x] = y;
            border_in_[y] = x;
        }
    }
}

}  // namespace pmtok
