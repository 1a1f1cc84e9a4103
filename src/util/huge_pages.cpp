#include "util/huge_pages.hpp"

#include "pmtok/memory.hpp"

#include <atomic>
#include <cstdint>
#include <mutex>

#if defined(__linux__)
#include <pthread.h>
#include <sys/mman.h>
#endif
#if __has_include(<sanitizer/asan_interface.h>)
#include <sanitizer/asan_interface.h>  // its poisoning macros do nothing without AddressSanitizer
#endif
#ifndef ASAN_POISON_MEMORY_REGION
#define ASAN_POISON_MEMORY_REGION(addr, size) ((void)(addr), (void)(size))
#define ASAN_UNPOISON_MEMORY_REGION(addr, size) ((void)(addr), (void)(size))
#endif

namespace pmtok::large_block {
namespace {

constexpr size_t kHuge = size_t(2) << 20;
std::atomic<size_t> g_live{0};
std::atomic<void (*)(std::ptrdiff_t)> g_observer{nullptr};

size_t rounded(size_t bytes) { return (bytes + kHuge - 1) / kHuge * kHuge; }

void account(std::ptrdiff_t delta) {
    g_live.fetch_add(size_t(delta));  // wraps correctly for negative deltas
    if (auto* observer = g_observer.load(std::memory_order_relaxed)) observer(delta);
}

}  // namespace

#if defined(__linux__)
namespace {

struct Block {
    void* p;
    size_t size;  // as mapped
};

// AddressSanitizer does not see blocks mapped behind its back, so pmtok tells it: a block is
// poisoned while it is spare (a use after free) and beyond the bytes asked for (an overrun), so the
// sanitizer builds test the allocator production uses.
void lend(const Block& b, size_t bytes) {
    ASAN_UNPOISON_MEMORY_REGION(b.p, bytes);
    const size_t used = (bytes + 7) & ~size_t(7);  // poisoning works in 8-byte granules
    if (used < b.size) ASAN_POISON_MEMORY_REGION(static_cast<char*>(b.p) + used, b.size - used);
}
void take_back(const Block& b) { ASAN_POISON_MEMORY_REGION(b.p, b.size); }
void unmap(const Block& b) {
    ASAN_UNPOISON_MEMORY_REGION(b.p, b.size);  // the addresses may be mapped again by anyone
    munmap(b.p, b.size);
}

// Every mapped block, and the freed ones kept for reuse (spares). Reusing a spare touches warm
// pages instead of faulting in fresh huge pages, which the kernel must zero: about 5 % of a
// 100k-face encode here. A few dozen blocks are live at most, so lists do.
constexpr size_t kMaxSpares = kSpareBytes / kHuge;  // each spare is at least one huge page
struct Blocks {
    Blocks() { spare.reserve(kMaxSpares); }  // so that deallocate() never allocates
    std::mutex mutex;
    std::vector<Block> in_use, spare;
    size_t spare_bytes = 0;
};
Blocks& blocks();
// fork() copies only the forking thread: were another one inside allocate(), the child's copy of
// the lock would stay taken forever. So a fork waits for the lock, as glibc's malloc does for its own.
void lock_for_fork() { blocks().mutex.lock(); }
void unlock_after_fork() { blocks().mutex.unlock(); }
Blocks& blocks() {
    static Blocks* b = [] {
        Blocks* created = new Blocks;  // never destroyed: vectors may be freed during static destruction
        pthread_atfork(lock_for_fork, unlock_after_fork, unlock_after_fork);
        return created;
    }();
    return *b;
}
// Set up at load time, before any thread: a fork in one thread while another was still setting
// up (the fork handlers not yet registered) would leave the child's copy of the static's guard
// taken forever, and the child's first allocate() would wait on it.
[[maybe_unused]] const bool g_blocks_ready = (blocks(), true);

void* map_block(size_t size) {
    // Over-map by one huge page, then cut the ends off so that the block starts on a 2 MiB boundary
    // (the kernel backs only aligned 2 MiB ranges with huge pages).
    void* raw = mmap(nullptr, size + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const uintptr_t start = uintptr_t(raw), aligned = (start + kHuge - 1) & ~uintptr_t(kHuge - 1);
    if (aligned > start) munmap(raw, aligned - start);
    if (const size_t tail = start + kHuge - aligned) munmap(reinterpret_cast<void*>(aligned + size), tail);
#if defined(MADV_HUGEPAGE)
    madvise(reinterpret_cast<void*>(aligned), size, MADV_HUGEPAGE);  // advice only: may be ignored
#endif
    return reinterpret_cast<void*>(aligned);
}

}  // namespace

void* allocate(size_t bytes) {
    const size_t size = rounded(bytes);
    Blocks& b = blocks();
    Block got{nullptr, 0};
    {
        std::lock_guard<std::mutex> lock(b.mutex);
        size_t best = b.spare.size();
        for (size_t i = 0; i < b.spare.size(); ++i)  // the smallest spare that wastes at most half
            if (b.spare[i].size >= size && b.spare[i].size <= 2 * size &&
                (best == b.spare.size() || b.spare[i].size < b.spare[best].size))
                best = i;
        if (best < b.spare.size()) {
            got = b.spare[best];
            b.spare.erase(b.spare.begin() + std::ptrdiff_t(best));
            b.spare_bytes -= got.size;
        }
    }
    if (!got.p) got = {map_block(size), size};
    try {
        std::lock_guard<std::mutex> lock(b.mutex);
        b.in_use.push_back(got);
    } catch (...) {
        unmap(got);
        throw;
    }
    lend(got, bytes);
    account(std::ptrdiff_t(got.size));
    return got.p;
}

void deallocate(void* p, size_t) {
    if (!p) return;
    Blocks& b = blocks();
    Block to_unmap[kMaxSpares + 1];  // deallocate() runs in destructors: no allocation here
    size_t unmaps = 0, size = 0;
    {
        std::lock_guard<std::mutex> lock(b.mutex);
        size_t i = b.in_use.size();
        while (i > 0 && b.in_use[i - 1].p != p) --i;
        if (i == 0) return;  // not ours: cannot happen through HugePageAllocator
        const Block block = b.in_use[i - 1];
        b.in_use.erase(b.in_use.begin() + std::ptrdiff_t(i - 1));
        size = block.size;
        if (block.size > kSpareBytes) {
            to_unmap[unmaps++] = block;
        } else {
            while (b.spare_bytes + block.size > kSpareBytes) {  // the oldest spares make room
                to_unmap[unmaps++] = b.spare.front();
                b.spare_bytes -= b.spare.front().size;
                b.spare.erase(b.spare.begin());
            }
            take_back(block);
            b.spare.push_back(block);
            b.spare_bytes += block.size;
        }
    }
    for (size_t i = 0; i < unmaps; ++i) unmap(to_unmap[i]);
    account(-std::ptrdiff_t(size));
}

void release_spares() {
    Blocks& b = blocks();
    std::lock_guard<std::mutex> lock(b.mutex);
    for (const Block& u : b.spare) unmap(u);
    b.spare.clear();  // keeps the reserved capacity
    b.spare_bytes = 0;
}

size_t spare_bytes() {
    Blocks& b = blocks();
    std::lock_guard<std::mutex> lock(b.mutex);
    return b.spare_bytes;
}
#else
void* allocate(size_t bytes) {
    void* p = ::operator new(bytes, std::align_val_t(kHuge));
    account(std::ptrdiff_t(rounded(bytes)));
    return p;
}

void deallocate(void* p, size_t bytes) {
    if (!p) return;
    ::operator delete(p, std::align_val_t(kHuge));
    account(-std::ptrdiff_t(rounded(bytes)));
}

void release_spares() {}

size_t spare_bytes() { return 0; }
#endif

size_t live_bytes() { return g_live.load(); }

void set_observer(void (*observer)(std::ptrdiff_t)) { g_observer.store(observer); }

}  // namespace pmtok::large_block

namespace pmtok {

void advise_huge_pages(const void* data, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    using large_block::kHuge;
    const uintptr_t begin = (uintptr_t(data) + kHuge - 1) & ~(kHuge - 1);
    const uintptr_t end = (uintptr_t(data) + bytes) & ~(kHuge - 1);
    if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice only
#else
    (void)data, (void)bytes;
#endif
}

// The public face of the spare blocks (pmtok/memory.hpp).
size_t cached_memory_bytes() { return large_block::spare_bytes(); }
void release_cached_memory() { large_block::release_spares(); }

}  // namespace pmtok
