// A parallel loop with results in input order, for the tools and the dataset builder.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace pmtok {

// Runs work(i) for i in [0, n) on `jobs` threads and hands each result to in_order(i, result) in
// increasing i (as soon as every earlier result has been handed over), from whichever thread finished
// it, one call at a time; in_order may change or move out the result it gets. Returns the results
// in input order. An exception thrown by work or in_order
// stops the loop and is rethrown after every thread has joined.
template <class R>
std::vector<R> parallel_map(size_t n, unsigned jobs, const std::function<R(size_t)>& work,
                            const std::function<void(size_t, R&)>& in_order = {}) {
    std::vector<R> results(n);
    std::vector<char> ready(n, 0);
    std::atomic<size_t> next{0};
    std::atomic<bool> stop{false};
    std::mutex mutex;
    size_t delivered = 0;
    std::exception_ptr failure;
    auto worker = [&] {
        for (;;) {
            if (stop) return;
            const size_t i = next++;
            if (i >= n) return;
            try {
                R r = work(i);
                std::lock_guard<std::mutex> lock(mutex);
                results[i] = std::move(r);
                ready[i] = 1;
                while (delivered < n && ready[delivered]) {
                    if (in_order) in_order(delivered, results[delivered]);
                    ++delivered;
                }
            } catch (...) {
                std::lock_guard<std::mutex> lock(mutex);
                if (!failure) failure = std::current_exception();
                stop = true;
                return;
            }
        }
    };
    const size_t threads = std::min<size_t>(std::max(1u, jobs), n);
    if (threads <= 1) {
        worker();
    } else {
        std::vector<std::thread> pool;
        pool.reserve(threads);
        for (size_t t = 0; t < threads; ++t) pool.emplace_back(worker);
        for (std::thread& t : pool) t.join();
    }
    if (failure) std::rethrow_exception(failure);
    return results;
}

}  // namespace pmtok
