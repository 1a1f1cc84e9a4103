// Little- and big-endian loads and stores of plain values at any alignment, whatever the host's
// byte order: binary mesh formats (src/io) and the view page's typed arrays.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <utility>

namespace pmtok {

inline bool host_is_big_endian() {
    const uint16_t one = 1;
    unsigned char b;
    std::memcpy(&b, &one, 1);
    return b == 0;
}

// Loads a T stored at p (any alignment) in little (big = false) or big endian byte order.
template <typename T>
inline T load(const unsigned char* p, bool big = false) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, p, sizeof(T));
    if (big != host_is_big_endian()) {
        for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
}

// Appends T in little endian byte order.
template <typename T>
inline void append_le(std::string& out, T v) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (host_is_big_endian()) {
        for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    }
    out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

}  // namespace pmtok
