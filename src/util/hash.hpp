// FNV-1a 64: the content hash of dataset inputs (and their augmentation key) and of run identities.
// Its value is part of the dataset format, so it must never change.
#pragma once

#include <cstddef>
#include <cstdint>

namespace pmtok {

constexpr uint64_t kFnvOffset = 0xcbf29ce484222325ULL;

inline uint64_t fnv1a(const void* data, size_t n, uint64_t h = kFnvOffset) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
    return h;
}

}  // namespace pmtok
