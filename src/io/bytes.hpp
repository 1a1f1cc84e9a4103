// Private to src/io: a bounds-checked reader of binary data (binary PLY and STL, GLB), over the
// byte-order loads of util/byte_order.hpp.
#pragma once

#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "pmtok/error.hpp"
#include "util/byte_order.hpp"

namespace pmtok::io {

// ---- binary access (loads and stores: util/byte_order.hpp) --------------------------------------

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
