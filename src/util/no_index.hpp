// The one "no vertex / no corner / no entry" value of every index array in pmtok.
#pragma once

#include <cstdint>

namespace pmtok {

constexpr uint32_t kNoIndex = ~uint32_t(0);

}  // namespace pmtok
