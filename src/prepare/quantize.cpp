#include <cmath>

#include "pmtok/prepare.hpp"
#include "prepare/frame.hpp"
#include "util/fp.hpp"

namespace pmtok {

void normalize(Mesh& mesh, const Bounds& b) {
    const auto [center, extent] = normalization_frame(b);
    // Evaluated exactly as the reference writes it, so grid cells agree bit for bit. No product here or
    // in quantize_coordinate() feeds an addition, so there is nothing to contract (util/fp.hpp).
    for (Vec3& p : mesh.positions)
        for (int a = 0; a < 3; ++a) p[a] = (p[a] - center[a]) * 2 / extent;
}

uint16_t quantize_coordinate(double normalized, uint32_t bins) {
    const double cell = std::floor((normalized + 1) / 2 * bins);
    if (!(cell > 0)) return 0;  // also catches -0.0 and NaN
    if (cell >= bins - 1) return static_cast<uint16_t>(bins - 1);
    return static_cast<uint16_t>(cell);
}

double dequantize_coordinate(uint16_t q, uint32_t bins) { return (q + 0.5) / bins * 2 - 1; }

QuantizedMesh quantize(const Mesh& normalized, uint32_t bins) {
    QuantizedMesh out;
    out.bins = bins;
    out.positions.resize(normalized.positions.size());
    for (size_t i = 0; i < normalized.positions.size(); ++i)
        for (int a = 0; a < 3; ++a) out.positions[i][a] = quantize_coordinate(normalized.positions[i][a], bins);
    out.faces = normalized.faces;
    return out;
}

Mesh dequantize(const QuantizedMesh& mesh) {
    Mesh out;
    out.positions.resize(mesh.positions.size());
    for (size_t i = 0; i < mesh.positions.size(); ++i)
        for (int a = 0; a < 3; ++a) out.positions[i][a] = dequantize_coordinate(mesh.positions[i][a], mesh.bins);
    out.faces = mesh.faces;
    return out;
}

}  // namespace pmtok
