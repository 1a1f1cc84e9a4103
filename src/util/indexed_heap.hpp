// A 4-ary min-heap over ids 0..n-1 with a priority each, supporting update and removal by id: one
// entry per id, so no stale entries pile up (the simplifier re-prices edges after every collapse).
// Ties break by id, which keeps the order deterministic.
#pragma once

#include "util/no_index.hpp"
#include <cassert>
#include <cstdint>
#include <cstring>
#include <vector>

#include "util/huge_pages.hpp"

namespace pmtok {

class IndexedHeap {
public:
    static constexpr uint32_t kAbsent = kNoIndex;

    explicit IndexedHeap(size_t ids) : slot_(ids, kAbsent) { heap_.reserve(ids); }

    bool empty() const { return heap_.empty(); }
    bool contains(uint32_t id) const { return slot_[id] != kAbsent; }
    uint32_t top() const { return heap_[0].id(); }

    // Inserts id or changes its priority.
    void set(uint32_t id, double priority) {
        uint32_t i = slot_[id];
        if (i == kAbsent) {
            i = uint32_t(heap_.size());
            heap_.push_back(entry(priority, id));
            slot_[id] = i;
            up(i);
            return;
        }
        const Entry e = entry(priority, id);
        const bool lower = e < heap_[i];
        heap_[i] = e;
        lower ? up(i) : down(i);
    }

    void remove(uint32_t id) {
        const uint32_t i = slot_[id];
        if (i == kAbsent) return;
        slot_[id] = kAbsent;
        const Entry last = heap_.back();
        heap_.pop_back();
        if (i == heap_.size()) return;
        heap_[i] = last;
        slot_[last.id()] = i;
        up(i);
        down(slot_[last.id()]);
    }

    // A hint that id's priority is set or removed soon: loads its slot.
    void prefetch_slot(uint32_t id) const { __builtin_prefetch(&slot_[id]); }

    uint32_t pop() {
        const uint32_t id = heap_[0].id();
        remove(id);
        return id;
    }

private:
    // The priority as an integer of the same order (the IEEE bits, sign-folded; -0 counted as +0,
    // as double comparison does), so that (priority, id) compares as one 128-bit number: no
    // unpredictable branch when a sift picks the least of four children. A NaN has no place in that
    // order; the simplifier's costs are finite (quadrics of grid points).
    struct Entry {
        unsigned __int128 rank;  // key << 32 | id
        uint32_t id() const { return uint32_t(rank); }
        bool operator<(const Entry& o) const { return rank < o.rank; }
    };
    static Entry entry(double priority, uint32_t id) {
        assert(priority == priority);  // not NaN
        constexpr uint64_t kSign = uint64_t(1) << 63;
        uint64_t bits;
        std::memcpy(&bits, &priority, sizeof bits);
        if (bits == kSign) bits = 0;  // -0 as +0 (in integers, which no float option may fold)
        const uint64_t key = bits & kSign ? ~bits : bits | kSign;
        return {(static_cast<unsigned __int128>(key) << 32) | id};
    }

    void place(uint32_t i, const Entry& e) {
        heap_[i] = e;
        slot_[e.id()] = i;
    }
    void up(uint32_t i) {
        const Entry e = heap_[i];
        while (i > 0) {
            const uint32_t parent = (i - 1) / 4;
            if (!(e < heap_[parent])) break;
            place(i, heap_[parent]);
            i = parent;
        }
        place(i, e);
    }
    void down(uint32_t i) {
        const Entry e = heap_[i];
        const uint32_t n = uint32_t(heap_.size());
        while (true) {
            const uint32_t first = 4 * i + 1;
            if (first >= n) break;
            // The grandchildren (16 entries from 16 i + 5, on at most 5 lines: one entry of each is
            // named) are asked for a level ahead: beyond the cached top of a large heap each level of
            // a descent is a miss, and this overlaps two of them.
            for (const uint32_t k : {5u, 9u, 13u, 17u, 20u})
                if (16 * i + k < n) __builtin_prefetch(&heap_[16 * i + k]);
            // The least of the four children, without a branch: which one wins is a coin toss to the
            // branch predictor.
            uint32_t best = first;
            unsigned __int128 best_rank = heap_[first].rank;
            const uint32_t last = first + 4 < n ? first + 4 : n;
            for (uint32_t c = first + 1; c < last; ++c) {
                const unsigned __int128 r = heap_[c].rank;
                const bool less = r < best_rank;
                best = less ? c : best;
                best_rank = less ? r : best_rank;
            }
            if (!(best_rank < e.rank)) break;
            place(i, heap_[best]);
            i = best;
        }
        place(i, e);
    }

    HugeVector<Entry> heap_;
    HugeVector<uint32_t> slot_;
};

}  // namespace pmtok
