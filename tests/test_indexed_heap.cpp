// The fast engine's priority queue (src/util/indexed_heap.hpp) against a plain ordered set: the same
// pops in the same order, whatever mix of inserts, changes and removals precedes them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "util/indexed_heap.hpp"

namespace pmtok {
namespace {

// What the heap must agree with: (priority, id) in double order, ties by id.
struct Reference {
    std::set<std::pair<double, uint32_t>> order;
    std::vector<double> priority;
    std::vector<bool> present;
    explicit Reference(size_t n) : priority(n), present(n) {}
    void set(uint32_t id, double p) {
        if (present[id]) order.erase({priority[id], id});
        order.insert({p, id}), priority[id] = p, present[id] = true;
    }
    void remove(uint32_t id) {
        if (present[id]) order.erase({priority[id], id}), present[id] = false;
    }
    uint32_t pop() {
        const uint32_t id = order.begin()->second;
        remove(id);
        return id;
    }
};

TEST(IndexedHeap, PopsInPriorityThenIdOrderUnderRandomChanges) {
    std::mt19937 rng(7);
    // Few distinct values, so ties (broken by id) are common; negative values and both zeros too.
    const std::vector<double> values = {-3.5, -1e-300, -0.0, 0.0, 1e-300, 0.25, 1.0, 1.0 + 1e-15, 7.0, 1e300};
    for (const size_t n : {1u, 2u, 5u, 64u, 1000u}) {
        IndexedHeap heap(n);
        Reference ref(n);
        for (int step = 0; step < 20000; ++step) {
            const uint32_t id = uint32_t(rng() % n);
            const int what = int(rng() % 10);
            if (what < 6) {
                const double p = values[rng() % values.size()];
                heap.set(id, p), ref.set(id, p);
            } else if (what < 8) {
                heap.remove(id), ref.remove(id);
            } else if (!ref.order.empty()) {
                ASSERT_FALSE(heap.empty());
                ASSERT_EQ(heap.top(), ref.order.begin()->second) << "n " << n << " step " << step;
                ASSERT_EQ(heap.pop(), ref.pop());
            }
            ASSERT_EQ(heap.empty(), ref.order.empty());
            ASSERT_EQ(heap.contains(id), bool(ref.present[id]));
        }
        while (!ref.order.empty()) ASSERT_EQ(heap.pop(), ref.pop());
        EXPECT_TRUE(heap.empty());
    }
}

TEST(IndexedHeap, MinusZeroTiesWithPlusZeroAndFallsBackToTheId) {
    IndexedHeap heap(3);
    heap.set(2, -0.0);
    heap.set(0, 0.0);
    heap.set(1, -0.0);
    EXPECT_EQ(heap.pop(), 0u);  // all three are equal as doubles: the smallest id first
    EXPECT_EQ(heap.pop(), 1u);
    EXPECT_EQ(heap.pop(), 2u);
    heap.set(0, 1.0);
    heap.set(1, -std::ldexp(1.0, -1074));  // the negative number closest to zero
    heap.set(2, -1.0);
    EXPECT_EQ(heap.pop(), 2u);
    EXPECT_EQ(heap.pop(), 1u);
    EXPECT_EQ(heap.pop(), 0u);
}

}  // namespace
}  // namespace pmtok
