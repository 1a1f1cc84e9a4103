// The strip's software rasterizer: orthographic camera, z-buffer, one Lambert shade per face.
#include <algorithm>
#include <cmath>
#include <limits>

#include "pictures/font.hpp"
#include "pmtok/error.hpp"
#include "pmtok/pictures.hpp"

namespace pmtok {
namespace {

struct Point3 {
    double x, y, z;
};

// The fixed view: a turn of 30 degrees about y, then 20 about x (the camera looks down -z).
Point3 view_rotate(const GridPoint& p, const Point3& centre) {
    const double kDegree = 3.14159265358979323846 / 180, kYaw = 30 * kDegree, kPitch = 20 * kDegree;
    const double x = p[0] - centre.x, y = p[1] - centre.y, z = p[2] - centre.z;
    const double x1 = std::cos(kYaw) * x + std::sin(kYaw) * z, z1 = -std::sin(kYaw) * x + std::cos(kYaw) * z;
    const double y2 = std::cos(kPitch) * y - std::sin(kPitch) * z1, z2 = std::sin(kPitch) * y + std::cos(kPitch) * z1;
    return {x1, y2, z2};
}

class Canvas {
public:
    Canvas(Image& image, const StripStyle& style) : image_(image), style_(style) {}

    void fill(int x0, int y0, int w, int h, const uint8_t* colour) {
        for (int y = y0; y < y0 + h; ++y)
            for (int x = x0; x < x0 + w; ++x) set(x, y, colour);
    }

    // One level into the tile whose left edge is x0, `centre` in its middle, grid cells `scale` pixels wide.
    void draw_mesh(const QuantizedMesh& mesh, int x0, const Point3& centre, double scale) {
        const int tile = style_.tile;
        std::vector<Point3> screen(mesh.positions.size());
        for (size_t i = 0; i < mesh.positions.size(); ++i) {
            const Point3 v = view_rotate(mesh.positions[i], centre);
            screen[i] = {tile * 0.5 + v.x * scale, tile * 0.5 - v.y * scale, v.z};
        }
        std::vector<double> depth(size_t(tile) * size_t(tile), -std::numeric_limits<double>::infinity());
        for (const Triangle& t : mesh.faces) {
            const Point3 a = screen[t[0]], b = screen[t[1]], c = screen[t[2]];
            // The normal in view space (screen y points down, so flip it back) gives the shade.
            const double ux = b.x - a.x, uy = a.y - b.y, uz = b.z - a.z;
            const double vx = c.x - a.x, vy = a.y - c.y, vz = c.z - a.z;
            const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
            const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
            const double lambert = len > 0 ? std::fabs(nz) / len : 0;
            uint8_t colour[3];
            for (int k = 0; k < 3; ++k) colour[k] = uint8_t(std::lround(style_.surface[k] * (0.25 + 0.75 * lambert)));

            const double area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
            if (area == 0) continue;
            const int xmin = std::max(0, int(std::floor(std::min({a.x, b.x, c.x}))));
            const int xmax = std::min(tile - 1, int(std::ceil(std::max({a.x, b.x, c.x}))));
            const int ymin = std::max(0, int(std::floor(std::min({a.y, b.y, c.y}))));
            const int ymax = std::min(tile - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
            for (int y = ymin; y <= ymax; ++y) {
                for (int x = xmin; x <= xmax; ++x) {
                    const double px = x + 0.5, py = y + 0.5;  // pixel centres
                    const double w0 = ((c.x - b.x) * (py - b.y) - (c.y - b.y) * (px - b.x)) / area;
                    const double w1 = ((a.x - c.x) * (py - c.y) - (a.y - c.y) * (px - c.x)) / area;
                    const double w2 = 1 - w0 - w1;
                    if (w0 < 0 || w1 < 0 || w2 < 0) continue;
                    const double z = w0 * a.z + w1 * b.z + w2 * c.z;
                    double& d = depth[size_t(y) * size_t(tile) + size_t(x)];
                    if (z <= d) continue;
                    d = z;
                    set(x0 + x, y, colour);
                }
            }
        }
    }

    // Text centred in the caption band under the tile at x0, glyphs scaled by 2.
    void draw_caption(const std::string& text, int x0) {
        const int kScale = 2, advance = (pictures::kGlyphWidth + 1) * kScale;
        const int width = int(text.size()) * advance - kScale;
        const int left = x0 + (style_.tile - width) / 2;
        const int top = style_.tile + (style_.caption - pictures::kGlyphHeight * kScale) / 2;
        for (size_t i = 0; i < text.size(); ++i) {
            const auto rows = pictures::glyph(text[i]);
            for (int r = 0; r < pictures::kGlyphHeight; ++r)
                for (int col = 0; col < pictures::kGlyphWidth; ++col)
                    if (rows[size_t(r)] & (0x10 >> col))
                        fill(left + int(i) * advance + col * kScale, top + r * kScale, kScale, kScale, style_.text);
        }
    }

private:
    void set(int x, int y, const uint8_t* colour) {
        if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) return;
        uint8_t* p = &image_.rgb[(size_t(y) * size_t(image_.width) + size_t(x)) * 3];
        p[0] = colour[0], p[1] = colour[1], p[2] = colour[2];
    }

    Image& image_;
    const StripStyle& style_;
};

}  // namespace

Image render_strip(const std::vector<QuantizedMesh>& levels, const std::vector<std::string>& captions,
                   const StripStyle& style) {
    if (captions.size() != levels.size())
        throw Error(ErrorKind::invalid_argument, "render_strip: " + std::to_string(levels.size()) + " levels but " +
                                                     std::to_string(captions.size()) + " captions");
    if (style.tile < 16 || style.tile > 4096 || style.caption < 0 || style.caption > 4096)
        throw Error(ErrorKind::invalid_argument, "render_strip: tile size out of range (16..4096)");
    Image image;
    image.width = style.tile * int(levels.size());
    image.height = style.tile + style.caption;
    image.rgb.assign(size_t(image.width) * size_t(image.height) * 3, 0);
    Canvas canvas(image, style);
    canvas.fill(0, 0, image.width, image.height, style.background);

    // One frame for every level: the bounding box of all their positions, its diagonal filling 90%.
    bool any = false;
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (const QuantizedMesh& m : levels)
        for (const GridPoint& p : m.positions)
            for (int k = 0; k < 3; ++k) {
                lo[k] = any ? std::min(lo[k], double(p[size_t(k)])) : p[size_t(k)];
                hi[k] = any ? std::max(hi[k], double(p[size_t(k)])) : p[size_t(k)];
                any = any || k == 2;
            }
    const Point3 centre{(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2};
    const double diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                      (hi[2] - lo[2]) * (hi[2] - lo[2]));
    const double scale = 0.9 * style.tile / std::max(diagonal, 1.0);
    for (size_t i = 0; i < levels.size(); ++i) {
        canvas.draw_mesh(levels[i], int(i) * style.tile, centre, scale);
        canvas.draw_caption(captions[i], int(i) * style.tile);
    }
    return image;
}

}  // namespace pmtok
