// A small open-addressing hash map from 64-bit keys to values: linear probing, backward-shift
// erase, power-of-two capacity. Used on hot paths (position lookup per token), where
// std::unordered_map's node allocations dominate.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "pmtok/types.hpp"
#include "util/huge_pages.hpp"

namespace pmtok {

inline uint64_t pack(const GridPoint& p) { return (uint64_t(p[0]) << 32) | (uint64_t(p[1]) << 16) | uint64_t(p[2]); }

template <typename V>
class FlatMap64 {
public:
    static constexpr uint64_t kEmpty = ~uint64_t(0);

    explicit FlatMap64(size_t expected = 16) { rehash(capacity_for(expected)); }

    size_t size() const { return size_; }
    void reserve(size_t n) {
        if (capacity_for(n) > slots_.size()) rehash(capacity_for(n));
    }

    const V* find(uint64_t key) const {
        for (size_t i = home(key);; i = (i + 1) & mask_) {
            if (slots_[i].first == key) return &slots_[i].second;
            if (slots_[i].first == kEmpty) return nullptr;
        }
    }
    V* find(uint64_t key) { return const_cast<V*>(static_cast<const FlatMap64*>(this)->find(key)); }
    // A hint that find(key) or insert(key) comes soon: loads the key's home slot.
    void prefetch(uint64_t key) const { __builtin_prefetch(&slots_[home(key)]); }

    // Inserts (key, value) unless key is present; returns the stored value and whether it was new.
    std::pair<V*, bool> insert(uint64_t key, const V& value) {
        if ((size_ + 1) * 4 > slots_.size() * 3) rehash(slots_.size() * 2);
        for (size_t i = home(key);; i = (i + 1) & mask_) {
            if (slots_[i].first == key) return {&slots_[i].second, false};
            if (slots_[i].first == kEmpty) {
                slots_[i] = {key, value};
                ++size_;
                return {&slots_[i].second, true};
            }
        }
    }

    bool erase(uint64_t key) {
        size_t i = home(key);
        while (slots_[i].first != key) {
            if (slots_[i].first == kEmpty) return false;
            i = (i + 1) & mask_;
        }
        // Backward-shift: move later entries of the probe run into the hole so lookups stay correct.
        for (size_t j = (i + 1) & mask_;; j = (j + 1) & mask_) {
            if (slots_[j].first == kEmpty) break;
            const size_t h = home(slots_[j].first);
            const bool movable = (i <= j) ? (h <= i || h > j) : (h <= i && h > j);
            if (movable) {
                slots_[i] = slots_[j];
                i = j;
            }
        }
        slots_[i].first = kEmpty;
        --size_;
        return true;
    }

private:
    static size_t capacity_for(size_t n) {
        size_t c = 16;
        while (c * 3 < n * 4 + 4) c *= 2;
        return c;
    }
    size_t home(uint64_t key) const {
        key ^= key >> 33;
        key *= 0xff51afd7ed558ccdULL;
        key ^= key >> 33;
        return size_t(key) & mask_;
    }
    void rehash(size_t capacity) {
        HugeVector<std::pair<uint64_t, V>> old(capacity, {kEmpty, V{}});
        old.swap(slots_);
        mask_ = capacity - 1;
        size_ = 0;
        for (const auto& slot : old)
            if (slot.first != kEmpty) insert(slot.first, slot.second);
    }

    HugeVector<std::pair<uint64_t, V>> slots_;
    size_t mask_ = 0;
    size_t size_ = 0;
};

}  // namespace pmtok
