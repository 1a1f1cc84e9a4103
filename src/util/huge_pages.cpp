#include "util/huge_pages.hpp"

#include <atomic>
#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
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

// AddressSanitizer cannot see overruns of blocks mapped behind its back: such builds take the
// portable path, which allocates exactly `bytes`.
#if defined(__linux__) && !defined(__SANITIZE_ADDRESS__)
void* allocate(size_t bytes) {
    const size_t size = rounded(bytes);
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
    account(std::ptrdiff_t(size));
    return reinterpret_cast<void*>(aligned);
}

void deallocate(void* p, size_t bytes) {
    if (!p) return;
    const size_t size = rounded(bytes);
    munmap(p, size);
    account(-std::ptrdiff_t(size));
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
#endif

size_t live_bytes() { return g_live.load(); }

void set_observer(void (*observer)(std::ptrdiff_t)) { g_observer.store(observer); }

}  // namespace pmtok::large_block
