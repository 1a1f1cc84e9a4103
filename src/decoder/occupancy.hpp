// Which grid positions hold a vertex, by prefix (x, then y given x, then z), so the decoder's checks
// and masks cost what they find rather than `bins` lookups. Shared by M0 and the split phase: the
// occupancy M0 builds is the one the splits start from.
#pragma once

#include <cstdint>
#include <vector>

#include "pmtok/types.hpp"
#include "util/flat_map.hpp"

namespace pmtok {

class GridOccupancy {
public:
    GridOccupancy() = default;
    explicit GridOccupancy(uint32_t bins) : bins_(bins), count_x_(bins, 0), ys_of_(bins) {}

    // Precondition: p is on the grid and not added before.
    void add(const GridPoint& p) {
        if (count_x_[p[0]]++ == 0) xs_.push_back(p[0]);
        if (uint64_t(count_x_[p[0]]) == uint64_t(bins_) * bins_) full_xs_.push_back(p[0]);
        auto [column, fresh] = column_of_.insert(xy_key(p[0], p[1]), uint32_t(zs_of_.size()));
        if (fresh) {
            zs_of_.emplace_back();
            ys_of_[p[0]].push_back(p[1]);
        }
        zs_of_[*column].push_back(p[2]);
    }

    uint32_t in_plane(uint16_t x) const { return count_x_[x]; }
    const std::vector<uint16_t>& xs() const { return xs_; }                  // the x values present
    const std::vector<uint16_t>& full_xs() const { return full_xs_; }        // planes wholly taken (rare)
    const std::vector<uint16_t>& ys(uint16_t x) const { return ys_of_[x]; }  // y values present at x
    // The z values present at (x, y); empty when none.
    const std::vector<uint16_t>& column(uint16_t x, uint16_t y) const {
        static const std::vector<uint16_t> kNone;
        const uint32_t* c = column_of_.find(xy_key(x, y));
        return c ? zs_of_[*c] : kNone;
    }
    uint32_t in_column(uint16_t x, uint16_t y) const { return uint32_t(column(x, y).size()); }
    bool plane_has_free(uint16_t x) const { return uint64_t(count_x_[x]) < uint64_t(bins_) * bins_; }
    bool column_has_free(uint16_t x, uint16_t y) const { return in_column(x, y) < bins_; }

private:
    static uint64_t xy_key(uint16_t x, uint16_t y) { return (uint64_t(x) << 16) | y; }

    uint32_t bins_ = 0;
    std::vector<uint32_t> count_x_;  // vertices per x value
    std::vector<uint16_t> xs_, full_xs_;
    std::vector<std::vector<uint16_t>> ys_of_;  // per x: the distinct y values present
    FlatMap64<uint32_t> column_of_;             // (x, y) -> index into zs_of_
    std::vector<std::vector<uint16_t>> zs_of_;  // per (x, y) column: the z values present
};

}  // namespace pmtok
