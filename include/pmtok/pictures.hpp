// Pictures of the level-of-detail chain: a PNG strip of levels side by side (pmtok lod --strip).
//
// Why a software rasterizer rather than a screenshot of the HTML viewer in headless Chromium: a strip
// is a few thousand flat-shaded triangles, which 150 lines of C++ draw in milliseconds wherever pmtok
// runs, with zlib as the only dependency and no GPU, driver or browser in the loop: the same input
// gives the same pixels, so tests can compare them exactly.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pmtok/types.hpp"

namespace pmtok {

// An 8-bit RGB image, rows top to bottom, 3 bytes per pixel.
struct Image {
    int width = 0, height = 0;
    std::vector<uint8_t> rgb;
    const uint8_t* pixel(int x, int y) const { return &rgb[(size_t(y) * size_t(width) + size_t(x)) * 3]; }
};

struct StripStyle {
    int tile = 256;    // width and height of each level's picture, in pixels (16..4096)
    int caption = 24;  // height of the caption band under each picture
    uint8_t background[3] = {255, 255, 255};
    uint8_t surface[3] = {110, 150, 200};  // lit by a light behind the camera, Lambert, both sides
    uint8_t text[3] = {0, 0, 0};
};
// The caption band's height and the glyphs drawn: digits, space, ',', '-', 'M', and a c e f l s v
// (enough for "3674 faces", "M0"); any other character is left blank.

// The levels side by side, left to right, each captioned below. Every level is seen from the same
// camera, framed on the bounding box of all the levels' positions: looking down -z after a turn of
// 30 degrees about y and 20 about x, orthographic, so the same grid cell lands on the same pixel
// in every tile. Throws Error(invalid_argument) when captions and levels differ in number or the
// tile size is out of range.
Image render_strip(const std::vector<QuantizedMesh>& levels, const std::vector<std::string>& captions,
                   const StripStyle& style = StripStyle{});

// PNG bytes (8-bit RGB, no interlace, zlib level 9): the same image gives the same bytes.
std::string encode_png(const Image& image);
// encode_png, written atomically (write_file_atomically); throws Error(io) naming the path.
void write_png(const std::string& path, const Image& image);

}  // namespace pmtok
