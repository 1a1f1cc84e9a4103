// A std::allocator for the big working arrays of the simplifier and the replay mesh. Blocks of
// 1 MiB or more are mapped directly, in whole 2 MiB units, with transparent huge pages asked for:
//  - these arrays are visited in random order, and with 4 KiB pages nearly every visit to a
//    million-face mesh also misses the TLB (dearer still in a VM, where a miss walks two page tables);
//  - a first touch of a 4 KiB page faults, and in a VM a fault can cost over 10 µs (measured here:
//    14 µs per 4 KiB page, 0.2 µs per 4 KiB of a huge page). Through malloc, whether an encode
//    pays those faults depended on what the process had allocated before (glibc's dynamic mmap
//    and trim thresholds), which moved the same encode's time by up to 2×.
// Freed blocks are kept mapped for reuse, up to kSpareBytes in all (release_spares() unmaps them).
// Smaller blocks go to operator new as usual.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace pmtok {

namespace large_block {
constexpr size_t kMinBytes = size_t(1) << 20;     // below this, operator new
constexpr size_t kSpareBytes = size_t(64) << 20;  // freed blocks kept for reuse, at most
// A block of at least `bytes` (>= kMinBytes), 2 MiB aligned; throws std::bad_alloc.
void* allocate(size_t bytes);
void deallocate(void* p, size_t bytes);
// Bytes of the blocks allocate() handed out and not yet deallocated, as mapped (whole 2 MiB
// units; a reused spare may be up to twice the request). For memory measurements.
size_t live_bytes();
// The freed blocks kept for reuse: their bytes, and unmapping them all.
size_t spare_bytes();
void release_spares();
// Called with +bytes / -bytes (as mapped) on every allocate / deallocate, as live_bytes() moves; one
// observer per process, nullptr to remove.
// For memory probes that also count operator new.
void set_observer(void (*observer)(std::ptrdiff_t delta));
}  // namespace large_block

template <typename T>
struct HugePageAllocator {
    using value_type = T;
    static constexpr bool over_aligned = alignof(T) > __STDCPP_DEFAULT_NEW_ALIGNMENT__;

    HugePageAllocator() = default;
    template <typename U>
    HugePageAllocator(const HugePageAllocator<U>&) {}

    T* allocate(size_t n) {
        const size_t bytes = n * sizeof(T);
        if (bytes >= large_block::kMinBytes) return static_cast<T*>(large_block::allocate(bytes));
        return static_cast<T*>(over_aligned ? ::operator new(bytes, std::align_val_t(alignof(T)))
                                            : ::operator new(bytes));
    }
    void deallocate(T* p, size_t n) {
        const size_t bytes = n * sizeof(T);
        if (bytes >= large_block::kMinBytes) large_block::deallocate(p, bytes);
        else if (over_aligned) ::operator delete(p, std::align_val_t(alignof(T)));
        else ::operator delete(p);
    }
    template <typename U>
    bool operator==(const HugePageAllocator<U>&) const {
        return true;
    }
    template <typename U>
    bool operator!=(const HugePageAllocator<U>&) const {
        return false;
    }
};

template <typename T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

// Asks for huge pages on the whole 2 MiB units inside [data, data + bytes). For memory that malloc
// handed out and nothing has touched yet: pages already faulted in stay as they are. glibc does the
// same with GLIBC_TUNABLES=glibc.malloc.hugetlb=1.
void advise_huge_pages(const void* data, size_t bytes);

// reserve() for the std::vectors the public API returns (which cannot take HugePageAllocator), with
// huge pages asked for on the new buffer before anything is written to it.
template <typename T, typename A>
void reserve_huge(std::vector<T, A>& v, size_t n) {
    if (n <= v.capacity()) return;
    v.reserve(n);
    advise_huge_pages(v.data() + v.size(), (v.capacity() - v.size()) * sizeof(T));
}

}  // namespace pmtok
