// M0 as the decoder reads it, face by face, and the rule that a face the mask lets start can always
// be finished.
#pragma once

#include "util/no_index.hpp"
#include <cstdint>
#include <utility>
#include <vector>

#include "decoder/occupancy.hpp"
#include "pmtok/types.hpp"
#include "util/flat_map.hpp"

namespace pmtok {

class BaseBuilder {
public:
    static constexpr uint32_t kNil = kNoIndex;
    enum class Verdict { ok, degenerate, edge_conflict, blocked };

    // strict: M0 must stay an oriented manifold after every face (the decoder's token-budget mode):
    // each corner that is already a vertex must share an edge of the new face with M0.
    explicit BaseBuilder(uint32_t bins = 0, bool strict = false) : bins_(bins), strict_(strict), occupancy_(bins) {}

    const std::vector<GridPoint>& positions() const { return positions_; }
    const std::vector<Triangle>& faces() const { return faces_; }
    uint32_t vertex(const GridPoint& p) const {
        const uint32_t* v = index_.find(pack(p));
        return v ? *v : kNil;
    }

    // The verdict on coordinate `value` completing `known` coordinates of corner `corner` (0..2) of
    // the next face, whose earlier corners are `face[0 .. corner)` and current corner's first
    // coordinates `face[corner][0 .. known)`. ok means a whole face the rules allow still exists:
    // three distinct positions, no directed edge used before, no edge with a third face.
    Verdict check(GridPoint face[3], int corner, int known, uint16_t value) const;
    // What check() says of every value at this point but those in `exceptions` (appended), so that
    // a mask costs what the exceptions cost rather than `bins` checks: ok or refused, or `each` when
    // every value must be checked (a nearly full grid).
    enum class Default { each, ok, refused };
    Default verdict_default(GridPoint face[3], int corner, int known, std::vector<uint16_t>& exceptions) const;

    void add_face(const GridPoint face[3]);
    // M0's occupancy, for the split phase to go on with (the builder is done then).
    GridOccupancy take_occupancy() { return std::move(occupancy_); }

private:
    // A fresh position (no vertex, not a corner of this face) never conflicts: its edges are all new.
    // So a face prefix can be finished when the rest can be fresh; only a crowded region is searched.
    bool corner_ok(const GridPoint face[3], int corner, Verdict* why) const;
    bool can_finish(GridPoint face[3], int corner, int known) const;
    uint64_t fresh(const GridPoint face[3], int corner, int known) const;  // in the region of the prefix
    bool edge_free(uint32_t a, uint32_t b) const;
    bool has_edge(uint32_t a, uint32_t b) const { return !edge_free(a, b); }

    // ---- strict mode ----
    // M0 is a manifold, so a vertex on the border has one border edge in and one out: u -> v with
    // no v -> u (into v), and v -> w with no w -> v (out of v). kNil for an interior or new vertex.
    uint32_t border_in(uint32_t v) const { return v == kNil || v >= border_in_.size() ? kNil : border_in_[v]; }
    uint32_t border_out(uint32_t v) const { return v == kNil || v >= border_out_.size() ? kNil : border_out_[v]; }
    // A whole face keeps M0 manifold: at each corner v that is a vertex, the next corner n has
    // n -> v or the previous p has v -> p (the face shares that edge, so it joins v's one fan).
    bool strict_face_ok(const GridPoint face[3]) const;
    bool strict_can_finish(GridPoint face[3], int corner, int known) const;
    // Whether some completion goes through a fresh position at `corner`, given the corners before.
    bool strict_fresh_route(const GridPoint face[3], int corner) const;

    uint32_t bins_;
    bool strict_;
    std::vector<uint32_t> border_in_, border_out_;  // strict mode only
    std::vector<GridPoint> positions_;
    std::vector<Triangle> faces_;
    FlatMap64<uint32_t> index_;          // position -> vertex
    FlatMap64<uint8_t> directed_edges_;  // (a, b) of every face edge a -> b
    GridOccupancy occupancy_;
    std::vector<uint16_t> crowded_planes_;                        // at most two positions free
    std::vector<std::pair<uint16_t, uint16_t>> crowded_columns_;  // at most two positions free
};

}  // namespace pmtok
