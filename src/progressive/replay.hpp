// The mutable mesh behind LodCursor and the token decoder: vertices with their incident faces, a
// position index, and apply/undo of vertex splits (docs/format.md gives the rule).
#pragma once

#include "util/no_index.hpp"
#include <cstdint>
#include <vector>

#include "pmtok/progressive.hpp"
#include "util/flat_map.hpp"
#include "util/huge_pages.hpp"

namespace pmtok {

// The corners (3 * face + i) at each vertex, unordered, each vertex's in one block of a shared pool:
// walking a star reads one block rather than chasing a linked list through memory. Blocks hold 8
// corners at first; a full one moves to a block twice its size. A block keeps its capacity when
// the list shrinks (apply() clears s's list and refills it), so it is stored, not derived from size.
class CornerLists {
public:
    void reserve(size_t vertices, size_t corners);
    void add_vertex() { spans_.push_back({allocate(kMinLogCapacity), 0, kMinLogCapacity}); }
    void pop_vertex();

    uint32_t size(uint32_t v) const { return spans_[v].size; }
    // Valid until the next push.
    const uint32_t* begin(uint32_t v) const { return pool_.data() + spans_[v].begin; }
    const uint32_t* end(uint32_t v) const { return begin(v) + size(v); }
    void push(uint32_t v, uint32_t corner) {
        Span& span = spans_[v];
        if (span.size == (uint32_t(1) << span.log_capacity)) grow(span);
        pool_[span.begin + span.size++] = corner;
    }
    void remove(uint32_t v, uint32_t corner);  // moves the last corner into its place
    void clear(uint32_t v) { spans_[v].size = 0; }

    void prefetch_span(uint32_t v) const { __builtin_prefetch(&spans_[v]); }
    void prefetch_block(uint32_t v) const {
        __builtin_prefetch(begin(v));
        __builtin_prefetch(end(v));  // where a push writes; also the block's second line, if any
    }

private:
    static constexpr uint32_t kMinLogCapacity = 3;
    struct Span {
        uint32_t begin;
        uint32_t size : 27, log_capacity : 5;  // 8 bytes a vertex
    };
    static_assert(sizeof(Span) == 8, "spans are visited at random: keep them small");
    uint32_t allocate(uint32_t log_capacity);
    void grow(Span& span);  // moves a full block to one twice as big
    void release(const Span& span) { free_[span.log_capacity].push_back(span.begin); }

    HugeVector<Span> spans_;
    HugeVector<uint32_t> pool_;
    std::vector<uint32_t> free_[32];  // released blocks by log2 capacity
};

class ReplayMesh {
public:
    static constexpr uint32_t kNil = kNoIndex;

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
    // The size of v's ring plus one at a border (the compact scheme's places, the gap included):
    // its face count, + 2 at a border. O(degree) reads; leaves the wedge scratch of apply() alone.
    uint32_t ring_places(uint32_t v) const;

    // Validates a split given by vertex ids (l / r may be kNil) and a new position t.
    SplitError check(uint32_t s, uint32_t l, uint32_t r, const GridPoint& t) const;
    SplitError check(const VSplit& split) const;
    // Applies a split that check() accepted.
    void apply(uint32_t s, uint32_t l, uint32_t r, const GridPoint& t);
    // Applies the split if check() accepts it; returns check()'s verdict.
    SplitError apply(const VSplit& split);
    // Applies splits[0, n) in order up to the first that check() refuses; returns how many it applied.
    size_t apply(const VSplit* splits, size_t n);
    // Undoes the most recent split.
    void undo();
    // The most recent split's s, and the corners (3 * face + i) it moved from s to t, in no order.
    // Precondition: applied() > 0.
    uint32_t last_s() const { return undo_.back().s; }
    void last_moved_corners(std::vector<uint32_t>& out) const;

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

    struct SplitIds {  // the vertices at a split's s, l and r; kNil where unknown (or not named)
        uint32_t s = kNil, l = kNil, r = kNil;
    };
    // `known` with its kNil ids looked up.
    SplitIds resolve(const VSplit& split, SplitIds known) const;
    SplitError apply(const VSplit& split, SplitIds known);
    // Loads what applying a split will read: its hash slots, then (depth 1 to 3, by ids) its
    // vertices' corner spans, their blocks, and s's faces.
    void prefetch_slots(const VSplit& split) const;
    void prefetch_star(SplitIds ids, int depth) const;

    struct Undo {
        uint32_t s;
        uint8_t added_faces;
    };

    std::vector<GridPoint> positions_;
    std::vector<Triangle> faces_;
    CornerLists corners_;
    FlatMap64<uint32_t> index_;
    HugeVector<Undo> undo_;
    mutable std::vector<Wedge> scratch_;
    std::vector<uint32_t> moved_;  // undo()'s corners to move back
    mutable uint32_t scratch_vertex_ = kNil;  // whose wedges scratch_ holds; reset by every change
};

}  // namespace pmtok
