// A std::allocator that asks Linux for transparent huge pages on large blocks. The simplifier and
// the replay mesh visit big arrays in random order; with 4 KiB pages nearly every visit to a
// million-face mesh also misses the TLB (dearer still in a VM, where a miss walks two page tables),
// and first touches fault page by page.
#pragma once

#include <new>
#include <vector>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace pmtok {

template <typename T>
struct HugePageAllocator {
    using value_type = T;
    static constexpr size_t kHuge = size_t(2) << 20;
    static constexpr size_t kWorth = size_t(16) << 20;  // below this, zeroing whole huge pages costs more
    static constexpr bool over_aligned = alignof(T) > __STDCPP_DEFAULT_NEW_ALIGNMENT__;

    HugePageAllocator() = default;
    template <typename U>
    HugePageAllocator(const HugePageAllocator<U>&) {}

    T* allocate(size_t n) {
        const size_t bytes = n * sizeof(T);
        if (bytes < kWorth) return static_cast<T*>(over_aligned ? ::operator new(bytes, std::align_val_t(alignof(T)))
                                                                : ::operator new(bytes));
        const size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
        void* p = ::operator new(rounded, std::align_val_t(kHuge));
#if defined(__linux__) && defined(MADV_HUGEPAGE)
        madvise(p, rounded, MADV_HUGEPAGE);  // advice only: failure just means small pages
#endif
        return static_cast<T*>(p);
    }
    void deallocate(T* p, size_t n) {
        if (n * sizeof(T) >= kWorth)
            ::operator delete(p, std::align_val_t(kHuge));
        else if (over_aligned)
            ::operator delete(p, std::align_val_t(alignof(T)));
        else
            ::operator delete(p);
    }
    template <typename U>
    bool operator==(const HugePageAllocator<U>&) const { return true; }
    template <typename U>
    bool operator!=(const HugePageAllocator<U>&) const { return false; }
};

template <typename T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace pmtok
