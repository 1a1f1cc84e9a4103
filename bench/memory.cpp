// pmtok_bench_memory: peak memory of encoding one large generated mesh (simplify + serialize from
// the prepared QuantizedMesh), in bytes per face. Two independent measures:
//   heap  — every operator new / delete of the process is counted (malloc_usable_size), and so are
//           the blocks pmtok maps itself (as mapped, in 2 MiB units): the peak of live bytes during
//           the encode minus the live bytes before it;
//   rss   — VmHWM after resetting it (/proc/self/clear_refs "5") right before the encode, minus
//           VmRSS at that moment (after malloc_trim), as the kernel sees it.
// Usage: pmtok_bench_memory [--mesh=ico8|torus1M|ico6|torus100k|torus1k] [--engine=fast|cgal] [--bins=N]
#include <malloc.h>

#include <algorithm>
#include <atomic>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <new>
#include <string>

#include "pmtok/prepare.hpp"
#include "pmtok/progressive.hpp"
#include "pmtok/tokens.hpp"
#include "src/util/huge_pages.hpp"
#include "src/util/stopwatch.hpp"
#include "tests/generators.hpp"

namespace {

using LL = long long;

std::atomic<LL> g_live{0}, g_peak{0};

void count(long long delta) {
    const long long now = g_live.fetch_add(delta) + delta;
    long long peak = g_peak.load();
    while (now > peak && !g_peak.compare_exchange_weak(peak, now)) {
    }
}
// pmtok maps its large working arrays itself (src/util/huge_pages.hpp), outside operator new.
void count_large_block(std::ptrdiff_t delta) { count(delta); }

void* counted_alloc(std::size_t n) {
    void* p = std::malloc(n ? n : 1);
    if (!p) throw std::bad_alloc();
    count(LL(malloc_usable_size(p)));
    return p;
}
void counted_free(void* p) {
    if (!p) return;
    count(-LL(malloc_usable_size(p)));
    std::free(p);
}
void* counted_aligned(std::size_t n, std::align_val_t a) {
    void* p = nullptr;
    if (posix_memalign(&p, std::max(sizeof(void*), std::size_t(a)), n ? n : 1) != 0) throw std::bad_alloc();
    count(LL(malloc_usable_size(p)));
    return p;
}

long long status_kb(const char* field) {
    std::ifstream in("/proc/self/status");
    std::string line;
    const size_t n = std::strlen(field);
    while (std::getline(in, line))
        if (line.compare(0, n, field) == 0) return std::atoll(line.c_str() + n + 1);
    return -1;
}

double cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

bool reset_hwm() {
    std::ofstream out("/proc/self/clear_refs");
    out << "5";
    out.flush();
    return bool(out);
}

}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
    try {
        return counted_alloc(n);
    } catch (...) {
        return nullptr;
    }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
    try {
        return counted_alloc(n);
    } catch (...) {
        return nullptr;
    }
}
void* operator new(std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }

int main(int argc, char** argv) {
    pmtok::large_block::set_observer(count_large_block);
    std::string mesh_name = "ico8", engine_name = "fast";
    uint32_t bins = 4096;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a.rfind("--mesh=", 0) == 0) mesh_name = a.substr(7);
        else if (a.rfind("--engine=", 0) == 0) engine_name = a.substr(9);
        else if (a.rfind("--bins=", 0) == 0) bins = uint32_t(std::stoul(a.substr(7)));
        else {
            std::fprintf(stderr,
                         "usage: %s [--mesh=ico8|torus1M|ico6|torus100k|torus1k] [--engine=fast|cgal] [--bins=N]\n",
                         argv[0]);
            return 2;
        }
    }
    pmtok::Mesh soup;
    if (mesh_name == "ico8") soup = pmtok::gen::icosphere(8);
    else if (mesh_name == "ico6") soup = pmtok::gen::icosphere(6);
    else if (mesh_name == "torus1M") soup = pmtok::gen::torus(1000, 500);
    else if (mesh_name == "torus100k") soup = pmtok::gen::torus(250, 200);
    else if (mesh_name == "torus1k") soup = pmtok::gen::torus(25, 20);
    else {
        std::fprintf(stderr, "unknown mesh %s\n", mesh_name.c_str());
        return 2;
    }
    const pmtok::Engine engine = pmtok::engine_from_string(engine_name);

    // prepare: measured the same way, for reference.
    long long live0 = g_live.load();
    g_peak.store(live0);
    pmtok::Prepared prepared = pmtok::prepare(soup, {bins});
    const long long prepare_peak = g_peak.load() - live0;
    if (!prepared.accepted()) {
        std::fprintf(stderr, "mesh rejected: %s\n", prepared.detail.c_str());
        return 1;
    }
    soup = pmtok::Mesh{};
    const pmtok::QuantizedMesh mesh = std::move(prepared.mesh);
    prepared = pmtok::Prepared{};
    const double faces = double(mesh.faces.size());
    const long long input_bytes =
        LL(mesh.positions.capacity() * sizeof(pmtok::GridPoint) + mesh.faces.capacity() * sizeof(pmtok::Triangle));

    malloc_trim(0);
    const long long rss_before_kb = status_kb("VmRSS:");
    const bool hwm_reset = reset_hwm();
    live0 = g_live.load();
    g_peak.store(live0);
    const auto start = pmtok::SteadyClock::now();
    const double cpu_start = cpu_seconds();
    size_t token_count = 0, vsplits = 0;
    long long result_bytes = 0;
    {
        const pmtok::ProgressiveMesh pm = pmtok::simplify(mesh, engine);
        const std::vector<pmtok::Token> tokens = pmtok::serialize(pm, pmtok::Vocabulary::reference(bins));
        token_count = tokens.size();
        vsplits = pm.splits.size();
        result_bytes = LL(tokens.capacity() * sizeof(pmtok::Token));
    }
    const double seconds = pmtok::seconds_since(start);
    const double cpu = cpu_seconds() - cpu_start;
    const long long heap_peak = g_peak.load() - live0;
    const long long hwm_kb = status_kb("VmHWM:");

    std::printf("mesh            %s (bins %u, engine %s)\n", mesh_name.c_str(), bins, engine_name.c_str());
    std::printf("faces           %.0f\n", faces);
    std::printf("vertices        %zu\n", mesh.positions.size());
    std::printf("vsplits         %zu\n", vsplits);
    std::printf("tokens          %zu (%.1f MB as uint16)\n", token_count, double(result_bytes) / 1e6);
    std::printf("encode_seconds  %.3f cpu (%.3f wall)\n", cpu, seconds);
    std::printf("input_bytes     %lld (%.1f B/face, the QuantizedMesh, not counted below)\n", input_bytes,
                double(input_bytes) / faces);
    std::printf("heap_peak       %lld bytes = %.1f B/face (above the live heap before the encode)\n", heap_peak,
                double(heap_peak) / faces);
    if (hwm_reset)
        std::printf("rss_peak        %lld bytes = %.1f B/face (VmHWM %lld kB - VmRSS before %lld kB)\n",
                    (hwm_kb - rss_before_kb) * 1024, double(hwm_kb - rss_before_kb) * 1024 / faces, hwm_kb,
                    rss_before_kb);
    else std::printf("rss_peak        n/a (cannot reset VmHWM)\n");
    std::printf("prepare_peak    %lld bytes = %.1f B/face (prepare() from the soup, for reference)\n", prepare_peak,
                double(prepare_peak) / faces);
    return 0;
}
