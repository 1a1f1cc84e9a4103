// Wall-clock seconds since a point in time, for the phase times that reports carry.
#pragma once

#include <chrono>

namespace pmtok {

using SteadyClock = std::chrono::steady_clock;

inline double seconds_since(SteadyClock::time_point start) {
    return std::chrono::duration<double>(SteadyClock::now() - start).count();
}

}  // namespace pmtok
