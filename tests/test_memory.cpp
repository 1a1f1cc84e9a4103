// The allocator behind the engines' large working arrays (src/util/huge_pages.hpp) and its public
// face (pmtok/memory.hpp).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <new>
#include <thread>
#include <vector>

#if defined(__linux__)
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#endif

#include "generators.hpp"
#include "pmtok/memory.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/progressive.hpp"
#include "util/huge_pages.hpp"

namespace pmtok {
namespace {

constexpr size_t kTwoMiB = size_t(2) << 20;

std::ptrdiff_t g_observed = 0;
size_t g_calls = 0;
void observe(std::ptrdiff_t delta) { g_observed += delta, ++g_calls; }

TEST(LargeBlock, SmallBlocksStayWithOperatorNew) {
    const size_t before = large_block::live_bytes();
    HugeVector<uint8_t> v(large_block::kMinBytes - 1, 7);
    EXPECT_EQ(large_block::live_bytes(), before);
    EXPECT_EQ(v.back(), 7);
}

TEST(LargeBlock, LargeBlocksAreWhole2MiBUnitsAndAligned) {
    large_block::release_spares();  // so that every block below is freshly mapped at its own size
    const size_t before = large_block::live_bytes();
    {
        HugeVector<uint32_t> v(large_block::kMinBytes / sizeof(uint32_t), 0);  // exactly the threshold
        EXPECT_EQ(reinterpret_cast<uintptr_t>(v.data()) % kTwoMiB, 0u);
        EXPECT_EQ(large_block::live_bytes() - before, kTwoMiB);
        HugeVector<uint64_t> w(kTwoMiB / sizeof(uint64_t) + 1, 0);  // one element over 2 MiB: two units
        EXPECT_EQ(reinterpret_cast<uintptr_t>(w.data()) % kTwoMiB, 0u);
        EXPECT_EQ(large_block::live_bytes() - before, 3 * kTwoMiB);
        w.back() = 42;  // the whole block is writable
        EXPECT_EQ(w.back(), 42u);
    }
    EXPECT_EQ(large_block::live_bytes(), before);
}

TEST(LargeBlock, GrowingAcrossTheThresholdKeepsTheContents) {
    const size_t before = large_block::live_bytes();
    {
        HugeVector<uint32_t> v;
        for (uint32_t i = 0; i < 3'000'000; ++i) v.push_back(i * 2654435761u);
        HugeVector<uint32_t> copy = v;
        for (uint32_t i = 0; i < 3'000'000; ++i) ASSERT_EQ(copy[i], i * 2654435761u) << i;
        HugeVector<uint32_t> moved = std::move(copy);
        EXPECT_EQ(moved, v);
        EXPECT_GT(large_block::live_bytes(), before);
    }
    EXPECT_EQ(large_block::live_bytes(), before);
}

TEST(LargeBlock, AnImpossibleBlockThrowsBadAlloc) {
#if !defined(__linux__)
    GTEST_SKIP() << "the portable path's operator new may abort under a sanitizer";
#endif
    const size_t before = large_block::live_bytes();
    EXPECT_THROW(large_block::allocate(size_t(1) << 60), std::bad_alloc);
    EXPECT_EQ(large_block::live_bytes(), before);
}

#if defined(__linux__)
TEST(LargeBlock, FreedBlocksAreReusedWithinTheSpareBudget) {
    large_block::release_spares();
    EXPECT_EQ(large_block::spare_bytes(), 0u);
    void* a = large_block::allocate(5 << 20);  // 6 MiB mapped
    large_block::deallocate(a, 5 << 20);
    EXPECT_EQ(large_block::spare_bytes(), 3 * kTwoMiB);
    void* b = large_block::allocate(1 << 20);  // 2 MiB: the spare would waste more than half, so fresh
    EXPECT_NE(b, a);
    const size_t before = large_block::live_bytes();
    void* c = large_block::allocate((4 << 20) + 1);  // 6 MiB: the spare
    EXPECT_EQ(c, a);
    EXPECT_EQ(large_block::live_bytes() - before, 3 * kTwoMiB);
    EXPECT_EQ(large_block::spare_bytes(), 0u);
    large_block::deallocate(b, 1 << 20);
    large_block::deallocate(c, (4 << 20) + 1);
    EXPECT_EQ(large_block::spare_bytes(), 4 * kTwoMiB);

    // Never more than the budget: the oldest spares are unmapped first; a block above it is not kept.
    std::vector<void*> many;
    for (size_t i = 0; i < large_block::kSpareBytes / kTwoMiB + 4; ++i) many.push_back(large_block::allocate(kTwoMiB));
    void* huge = large_block::allocate(large_block::kSpareBytes + 1);
    for (void* p : many) large_block::deallocate(p, kTwoMiB);
    EXPECT_EQ(large_block::spare_bytes(), large_block::kSpareBytes);
    large_block::deallocate(huge, large_block::kSpareBytes + 1);
    EXPECT_EQ(large_block::spare_bytes(), large_block::kSpareBytes);
    large_block::release_spares();
    EXPECT_EQ(large_block::spare_bytes(), 0u);
}

// A data loader forks workers from a process whose other threads may be encoding. A fork while
// one of them holds the block list's lock must not leave the child's copy locked forever.
TEST(LargeBlock, AChildForkedWhileAnotherThreadAllocatesCanAllocate) {
    std::atomic<bool> stop{false};
    std::thread churn([&] {
        while (!stop.load(std::memory_order_relaxed)) large_block::deallocate(large_block::allocate(kTwoMiB), kTwoMiB);
    });
    int hung = 0, failed = 0;
    for (int i = 0; i < 200 && hung == 0; ++i) {
        const pid_t child = fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            void* p = large_block::allocate(kTwoMiB);
            static_cast<char*>(p)[kTwoMiB - 1] = 1;
            large_block::deallocate(p, kTwoMiB);
            _exit(0);
        }
        int status = 0;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (waitpid(child, &status, WNOHANG) == 0) {
            if (std::chrono::steady_clock::now() > deadline) {
                kill(child, SIGKILL);
                waitpid(child, &status, 0);
                ++hung;
                break;
            }
            std::this_thread::sleep_for(std::chrono::microseconds(200));
        }
        if (!hung && !(WIFEXITED(status) && WEXITSTATUS(status) == 0)) ++failed;
    }
    stop = true;
    churn.join();
    EXPECT_EQ(hung, 0) << "a child deadlocked in allocate()";
    EXPECT_EQ(failed, 0);
}
#endif

#if defined(__SANITIZE_ADDRESS__)  // GCC
#define PMTOK_UNDER_ASAN 1
#elif defined(__has_feature)  // clang
#if __has_feature(address_sanitizer)
#define PMTOK_UNDER_ASAN 1
#endif
#endif
#if defined(PMTOK_UNDER_ASAN)
// The sanitizers see pmtok's own blocks: a write past the bytes asked for, and one into a block
// handed back (now a spare), are reported.
TEST(LargeBlockDeathTest, OverrunsAndUsesAfterFreeAreCaught) {
    ::testing::FLAGS_gtest_death_test_style = "threadsafe";
    char* p = static_cast<char*>(large_block::allocate(1000));
    p[999] = 1;  // inside: fine
    EXPECT_DEATH(static_cast<volatile char*>(p)[1024] = 1, "use-after-poison");
    large_block::deallocate(p, 1000);
    EXPECT_DEATH(static_cast<volatile char*>(p)[0] = 1, "use-after-poison");
    large_block::release_spares();
}
#endif

TEST(LargeBlock, TheObserverSeesEveryAllocateAndDeallocate) {
    large_block::release_spares();
    g_observed = 0, g_calls = 0;
    large_block::set_observer(observe);
    {
        HugeVector<char> a(5 << 20), b(1 << 20);
        EXPECT_EQ(g_observed, std::ptrdiff_t(3 * kTwoMiB + kTwoMiB));
    }
    large_block::set_observer(nullptr);
    EXPECT_EQ(g_observed, 0);
    EXPECT_EQ(g_calls, 4u);
    HugeVector<char> c(5 << 20);  // no observer any more
    EXPECT_EQ(g_calls, 4u);
}

// Through the public API: an encode large enough for mapped arrays leaves spares behind, which
// release_cached_memory() returns; a second encode gives the same result either way.
TEST(CachedMemory, AnEncodeLeavesSparesThatReleaseReturns) {
    const QuantizedMesh mesh = prepare(gen::torus(250, 200), {4096}).mesh;  // 100k faces
    release_cached_memory();
    EXPECT_EQ(cached_memory_bytes(), 0u);
    const ProgressiveMesh first = simplify(mesh);
#if defined(__linux__)
    EXPECT_GT(cached_memory_bytes(), 0u);  // the corner table, records and heap, freed at the end
#else
    EXPECT_EQ(cached_memory_bytes(), 0u);  // no mapped blocks: operator new serves them all
#endif
    EXPECT_LE(cached_memory_bytes(), large_block::kSpareBytes);
    release_cached_memory();
    EXPECT_EQ(cached_memory_bytes(), 0u);
    const ProgressiveMesh again = simplify(mesh);
    EXPECT_EQ(again.base.faces, first.base.faces);
    ASSERT_EQ(again.splits.size(), first.splits.size());
    for (size_t i = 0; i < first.splits.size(); ++i) ASSERT_EQ(again.splits[i].t, first.splits[i].t) << i;
}

}  // namespace
}  // namespace pmtok
