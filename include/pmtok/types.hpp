// Plain data types shared by every pmtok module. No CGAL, no OpenMesh: these are what users see.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace pmtok {

using Vec3 = std::array<double, 3>;
// A quantized position: each coordinate is a grid index in [0, bins). bins may reach 65531, so the
// coordinates are unsigned 16-bit.
using GridPoint = std::array<uint16_t, 3>;
// A triangle as three vertex indices; the order gives the orientation (counter-clockwise = front).
using Triangle = std::array<uint32_t, 3>;

// A triangle soup or mesh with real coordinates, as read from a file.
struct Mesh {
    std::vector<Vec3> positions;
    std::vector<Triangle> faces;
};

// One named number of a report (CleanReport, SequenceStats), so that every front lists the same
// fields under the same names: the CLI's JSON, token files, Python dicts.
struct Field {
    const char* name;
    double value;  // counts are exact (below 2^53)
    bool integer;  // a count, not a ratio
};

// A mesh on the integer grid [0, bins)^3.
struct QuantizedMesh {
    uint32_t bins = 128;
    std::vector<GridPoint> positions;
    std::vector<Triangle> faces;
};

}  // namespace pmtok
