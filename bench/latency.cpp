#include "latency.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "src/util/huge_pages.hpp"

namespace bench {
namespace {

struct Line {  // one cache line: the index of the next line to visit
    uint64_t next;
    char pad[56];
};
static_assert(sizeof(Line) == 64, "one cache line");

// Each load's address is the previous load's value, so nothing overlaps: ns per load is the
// latency of the level that holds `bytes`. The block comes from the allocator of the engine's
// working arrays (huge pages from 1 MiB), so TLB reach is the engine's too.
void memory_latency(benchmark::State& state, size_t bytes) {
    const size_t n = bytes / sizeof(Line);
    pmtok::HugeVector<Line> lines(n);
    std::vector<uint64_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin() + 1, order.end(), std::mt19937_64(1));  // one cycle through all lines
    for (size_t i = 0; i < n; ++i) lines[order[i]].next = order[(i + 1) % n];
    constexpr size_t kLoads = size_t(1) << 22;
    uint64_t at = 0;
    for (auto _ : state) {
        for (size_t i = 0; i < kLoads; ++i) at = lines[at].next;
        benchmark::DoNotOptimize(at);
    }
    state.counters["bytes"] = benchmark::Counter(double(bytes));
    state.counters["ns_per_load"] = benchmark::Counter(double(kLoads) * double(state.iterations()) * 1e-9,
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

}  // namespace

void register_memory_latency(bool smoke) {
    for (const size_t kib : {size_t(32), size_t(1) << 10, size_t(16) << 10, size_t(256) << 10}) {
        if (smoke && kib > (size_t(16) << 10)) continue;
        const std::string name =
            "memory_latency/" + (kib < 1024 ? std::to_string(kib) + "KiB" : std::to_string(kib >> 10) + "MiB");
        benchmark::RegisterBenchmark(name.c_str(), [kib](benchmark::State& s) { memory_latency(s, kib << 10); })
            ->Unit(benchmark::kMillisecond)
            ->Iterations(smoke ? 1 : 3);
    }
}

}  // namespace bench
