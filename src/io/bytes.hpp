// Private to src/io: little- and big-endian loads and stores, and a bounds-checked reader of binary
// data (binary PLY and STL, GLB).
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "pmtok/error.hpp"

namespace pmtok::io {

// ---- binary access -------------------------------------------------------------------------------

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

// Reads fixed-size values from a byte range; every read is checked against the end.
class ByteReader {
public:
    ByteReader(const unsigned char* begin, const unsigned char* end, bool big_endian)
        : p_(begin), end_(end), big_(big_endian) {}
    size_t remaining() const { return size_t(end_ - p_); }
    bool has(size_t n) const { return remaining() >= n; }
    const unsigned char* pos() const { return p_; }
    bool big_endian() const { return big_; }
    // Callers check has() first.
    template <typename T>
    T read_unchecked() {
        T v = load<T>(p_, big_);
        p_ += sizeof(T);
        return v;
    }
    void skip_unchecked(size_t n) { p_ += n; }

private:
    const unsigned char* p_;
    const unsigned char* end_;
    bool big_;
};

}  // namespace pmtok::io
