// NumPy .npy files of one dimension, written as NumPy writes them and read strictly.
#include <cstring>
#include <string>
#include <vector>

#include "pmtok/atomic_file.hpp"
#include "pmtok/error.hpp"
#include "pmtok/token_file.hpp"
#include "tokens/npy_header.hpp"
#include "util/read_file.hpp"

namespace pmtok {
namespace {

constexpr size_t kNpyAlign = 64;

[[noreturn]] void fail(ErrorKind kind, const std::string& name, const std::string& what) {
    throw Error(kind, name + ": " + what);
}

template <class T>
std::string npy_bytes(const std::vector<T>& values, const char* descr) {
    // The dictionary as NumPy's format.py writes it: keys sorted, repr'ed values, a trailing ", ".
    std::string dict = std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" +
                       std::to_string(values.size()) + ",), }";
    // NumPy leaves room to grow the first axis in place (GROWTH_AXIS_MAX_DIGITS = 21).
    const size_t digits = std::to_string(values.size()).size();
    if (digits < 21) dict.append(21 - digits, ' ');
    // Version 1.0 stores the header length in 2 bytes; 2.0 in 4.
    int major = 1;
    size_t prefix = kNpyMagic.size() + 2 + 2;
    size_t hlen = dict.size() + 1;  // + '\n'
    size_t pad = kNpyAlign - (prefix + hlen) % kNpyAlign;
    if (hlen + pad > 65535) {
        major = 2;
        prefix = kNpyMagic.size() + 2 + 4;
        pad = kNpyAlign - (prefix + hlen) % kNpyAlign;
    }
    const size_t header_len = hlen + pad;
    std::string out;
    out.reserve(prefix + header_len + values.size() * sizeof(T));
    out.append(kNpyMagic);
    out.push_back(char(major));
    out.push_back(0);
    const int len_bytes = major == 1 ? 2 : 4;
    for (int i = 0; i < len_bytes; ++i) out.push_back(char((header_len >> (8 * i)) & 0xff));
    out += dict;
    out.append(pad, ' ');
    out.push_back('\n');
    for (const T v : values)
        for (size_t i = 0; i < sizeof(T); ++i) out.push_back(char((uint64_t(v) >> (8 * i)) & 0xff));
    return out;
}

template <class T>
std::vector<T> parse_npy(const std::string& bytes, const std::string& name, const char* descr) {
    if (bytes.size() < kNpyMagic.size() || bytes.compare(0, kNpyMagic.size(), kNpyMagic) != 0)
        fail(ErrorKind::parse, name, "not an npy file (bad magic)");
    if (bytes.size() < kNpyMagic.size() + 2) fail(ErrorKind::parse, name, "npy file truncated in the version");
    const unsigned major = static_cast<unsigned char>(bytes[6]), minor = static_cast<unsigned char>(bytes[7]);
    if ((major != 1 && major != 2 && major != 3) || minor != 0)
        fail(ErrorKind::parse, name,
             "unsupported npy format version " + std::to_string(major) + "." + std::to_string(minor));
    const size_t len_bytes = major == 1 ? 2 : 4;
    const size_t prefix = kNpyMagic.size() + 2 + len_bytes;
    if (bytes.size() < prefix) fail(ErrorKind::parse, name, "npy file truncated in the header length");
    size_t header_len = 0;
    for (size_t i = 0; i < len_bytes; ++i) header_len |= size_t(static_cast<unsigned char>(bytes[8 + i])) << (8 * i);
    if (bytes.size() - prefix < header_len)
        fail(ErrorKind::parse, name,
             "npy header truncated (" + std::to_string(header_len) + " bytes announced, " +
                 std::to_string(bytes.size() - prefix) + " present)");
    const std::string header = bytes.substr(prefix, header_len);
    if (header.empty() || header.back() != '\n') fail(ErrorKind::parse, name, "npy header does not end with a newline");
    if (major != 3)
        for (const char c : header)
            if (static_cast<unsigned char>(c) >= 0x80) fail(ErrorKind::parse, name, "npy header is not ASCII");
    const NpyHeader h = parse_npy_header(header, name);
    if (h.descr != descr) fail(ErrorKind::parse, name, "npy dtype is '" + h.descr + "', expected '" + descr + "'");
    if (h.fortran_order) fail(ErrorKind::parse, name, "npy array is in Fortran order");
    if (h.shape.size() != 1)
        fail(ErrorKind::parse, name, "npy array has " + std::to_string(h.shape.size()) + " dimensions, expected 1");
    const uint64_t count = h.shape[0];
    const size_t data_bytes = bytes.size() - prefix - header_len;
    if (count > data_bytes / sizeof(T))
        fail(ErrorKind::parse, name,
             "npy data truncated: shape says " + std::to_string(count) + " items, the file holds " +
                 std::to_string(data_bytes) + " bytes");
    if (count * sizeof(T) != data_bytes)
        fail(ErrorKind::parse, name,
             "npy file has " + std::to_string(data_bytes - count * sizeof(T)) + " bytes after the data");
    std::vector<T> out(static_cast<size_t>(count));
    const unsigned char* p = reinterpret_cast<const unsigned char*>(bytes.data()) + prefix + header_len;
    for (size_t i = 0; i < out.size(); ++i) {
        uint64_t v = 0;
        for (size_t b = 0; b < sizeof(T); ++b) v |= uint64_t(p[i * sizeof(T) + b]) << (8 * b);
        out[i] = T(v);
    }
    return out;
}

}  // namespace

std::string npy_bytes_u16(const std::vector<uint16_t>& values) { return npy_bytes(values, "<u2"); }
std::string npy_bytes_u64(const std::vector<uint64_t>& values) { return npy_bytes(values, "<u8"); }
void write_npy_u16(const std::string& path, const std::vector<uint16_t>& values) {
    write_file_or_stdout(path, npy_bytes_u16(values));
}
void write_npy_u64(const std::string& path, const std::vector<uint64_t>& values) {
    write_file_or_stdout(path, npy_bytes_u64(values));
}
std::vector<uint16_t> parse_npy_u16(const std::string& bytes, const std::string& name) {
    return parse_npy<uint16_t>(bytes, name, "<u2");
}
std::vector<uint64_t> parse_npy_u64(const std::string& bytes, const std::string& name) {
    return parse_npy<uint64_t>(bytes, name, "<u8");
}
std::vector<uint16_t> read_npy_u16(const std::string& path) { return parse_npy_u16(read_file(path), path); }
std::vector<uint64_t> read_npy_u64(const std::string& path) { return parse_npy_u64(read_file(path), path); }

}  // namespace pmtok
