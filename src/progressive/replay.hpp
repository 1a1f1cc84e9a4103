// The mutable mesh behind LodCursor and the token decoder: vertices with their incident faces, a
// position index, and apply/undo of vertex splits (docs/format.md gives the rule).
#pragma once

#include <cstdint>
#include <vector>

#include "pmtok/progressive.hpp"
#include "util/flat_map.hpp"

namespace pmtok {

class ReplayMesh {
public:
    static constexpr uint32_t kNil = ~uint32_t(0);

    ReplayMesh() = default;
    // Precondition: `base` is a valid oriented manifold with unique positions (checked by callers).
    explicit ReplayMesh(const QuantizedMesh& base);

    const std::vector<GridPoint>& positions() const { return positions_; }
    const std::vector<Triangle>& faces() const { return faces_; }
    size_t applied() const { return undo_.size(); }
    void reserve(size_t vertices, size_t faces);

    // The vertex at p, or kNil.
    uint32_t find(const GridPoint& p) const {
        const uint32_t* v = index_.find(pack(p));
        return v ? *v : kNil;
    }

    // The ring of v: its neighbours in rotation order. For a boundary vertex it runs from the first to
    // the last boundary neighbour and `boundary` is set.
    void ring(uint32_t v, std::vector<uint32_t>& out, bool& boundary) const;

    // Validates a split given by vertex ids (l / r may be kNil) and a new position t.
    SplitError check(uint32_t s, uint32_t l, uint32_t r, const GridPoint& t) const;
    SplitError check(const VSplit& split) const;
    // Applies a split that check() accepted.
    void apply(uint32_t s, uint32_t l, uint32_t r, const GridPoint& t);
    // Applies the split if check() accepts it; returns check()'s verdict.
    SplitError apply(const VSplit& split);
    // A hint that `split` is applied soon: loads what its position lookups touch.
    void prefetch(const VSplit& split) const;
    // Undoes the most recent split.
    void undo();

    // True when the faces around v form one fan with manifold, consistently oriented edges.
    bool vertex_is_manifold(uint32_t v) const;
    // Checks every vertex whose star the most recent split changed (s, t and their neighbours):
    // with a valid mesh before the split, this proves the mesh after it valid. O(degree^2).
    bool last_split_is_manifold() const;

private:
    struct Wedge {  // a face (a, v, b) seen from v, through its corner 3 * face + i at v
        uint32_t a, b, corner;
        bool kept;  // apply(): the walk from l to r met this face
    };
    void wedges(uint32_t v, std::vector<Wedge>& out) const;
    void add_face(const Triangle& f);
    void link(uint32_t corner, uint32_t v) {
        next_corner_[corner] = first_corner_[v];
        first_corner_[v] = corner;
    }
    void unlink(uint32_t corner, uint32_t v);

    struct Undo {
        uint32_t s;
        uint8_t added_faces;
    };

    std::vector<GridPoint> positions_;
    std::vector<Triangle> faces_;
    // The corners at each vertex as a singly linked list (unordered): no allocation per vertex.
    std::vector<uint32_t> first_corner_;  // per vertex
    std::vector<uint32_t> next_corner_;   // per corner 3 * face + i
    FlatMap64<uint32_t> index_;
    std::vector<Undo> undo_;
    mutable std::vector<Wedge> scratch_;
    mutable uint32_t scratch_vertex_ = kNil;  // whose wedges scratch_ holds; reset by every change
};

}  // namespace pmtok
