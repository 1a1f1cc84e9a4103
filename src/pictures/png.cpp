// PNG writing: one IDAT of zlib-compressed rows, each with filter 0 (none).
#include <zlib.h>

#include "pmtok/atomic_file.hpp"
#include "pmtok/error.hpp"
#include "pmtok/pictures.hpp"

namespace pmtok {
namespace {

void append_be(std::string& out, uint32_t v) {
    for (int shift = 24; shift >= 0; shift -= 8) out += char((v >> shift) & 0xFF);
}

void append_chunk(std::string& out, const char* type, const std::string& data) {
    append_be(out, uint32_t(data.size()));
    const std::string body = std::string(type, 4) + data;
    out += body;
    append_be(out, uint32_t(crc32(0L, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()))));
}

}  // namespace

std::string encode_png(const Image& image) {
    if (image.width <= 0 || image.height <= 0 || image.rgb.size() != size_t(image.width) * size_t(image.height) * 3)
        throw Error(ErrorKind::invalid_argument, "encode_png: the pixels do not match the image size");
    const size_t row = size_t(image.width) * 3;
    std::string raw;
    raw.reserve((row + 1) * size_t(image.height));
    for (int y = 0; y < image.height; ++y) {
        raw += '\0';
        raw.append(reinterpret_cast<const char*>(image.pixel(0, y)), row);
    }
    uLongf packed_size = compressBound(uLong(raw.size()));
    std::string packed(packed_size, '\0');
    if (compress2(reinterpret_cast<Bytef*>(&packed[0]), &packed_size, reinterpret_cast<const Bytef*>(raw.data()),
                  uLong(raw.size()), 9) != Z_OK)
        throw Error(ErrorKind::io, "encode_png: zlib failed");
    packed.resize(packed_size);

    std::string header;
    append_be(header, uint32_t(image.width));
    append_be(header, uint32_t(image.height));
    header += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bits, RGB, deflate, filter set 0, no interlace
    std::string out = "\x89PNG\r\n\x1a\n";
    append_chunk(out, "IHDR", header);
    append_chunk(out, "IDAT", packed);
    append_chunk(out, "IEND", "");
    return out;
}

void write_png(const std::string& path, const Image& image) { write_file_atomically(path, encode_png(image)); }

}  // namespace pmtok
