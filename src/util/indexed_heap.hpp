// A 4-ary min-heap over ids 0..n-1 with a priority each, supporting update and removal by id: one
// entry per id, so no stale entries pile up (the simplifier re-prices edges after every collapse).
// Ties break by id, which keeps the order deterministic.
#pragma once

#include <cstdint>
#include <vector>

#include "util/huge_pages.hpp"

namespace pmtok {

class IndexedHeap {
public:
    static constexpr uint32_t kAbsent = ~uint32_t(0);

    explicit IndexedHeap(size_t ids) : slot_(ids, kAbsent) { heap_.reserve(ids); }

    bool empty() const { return heap_.empty(); }
    bool contains(uint32_t id) const { return slot_[id] != kAbsent; }
    uint32_t top() const { return heap_[0].id; }

    // Inserts id or changes its priority.
    void set(uint32_t id, double priority) {
        uint32_t i = slot_[id];
        if (i == kAbsent) {
            i = uint32_t(heap_.size());
            heap_.push_back({priority, id});
            slot_[id] = i;
            up(i);
            return;
        }
        const bool lower = Entry{priority, id} < heap_[i];
        heap_[i].priority = priority;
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
        slot_[last.id] = i;
        up(i);
        down(slot_[last.id]);
    }

    // A hint that id's priority is set or removed soon: loads its slot.
    void prefetch_slot(uint32_t id) const { __builtin_prefetch(&slot_[id]); }

    uint32_t pop() {
        const uint32_t id = heap_[0].id;
        remove(id);
        return id;
    }

private:
    struct Entry {
        double priority;
        uint32_t id;
        bool operator<(const Entry& o) const { return priority != o.priority ? priority < o.priority : id < o.id; }
    };

    void place(uint32_t i, const Entry& e) {
        heap_[i] = e;
        slot_[e.id] = i;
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
            // The grandchildren (16 entries, 5 lines) are asked for a level ahead: beyond the cached top
            // of a large heap each level of a descent is a miss, and this overlaps two of them.
            if (16 * i + 5 < n) {
                const char* grandchildren = reinterpret_cast<const char*>(&heap_[16 * i + 5]);
                for (int line = 0; line < 5; ++line) __builtin_prefetch(grandchildren + 64 * line);
            }
            uint32_t best = first;
            const uint32_t last = first + 4 < n ? first + 4 : n;
            for (uint32_t c = first + 1; c < last; ++c)
                if (heap_[c] < heap_[best]) best = c;
            if (!(heap_[best] < e)) break;
            place(i, heap_[best]);
            i = best;
        }
        place(i, e);
    }

    HugeVector<Entry> heap_;
    HugeVector<uint32_t> slot_;
};

}  // namespace pmtok
