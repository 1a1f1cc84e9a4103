// Garland-Heckbert plane quadrics as CGAL's GarlandHeckbert_plane_policies builds them: each face
// contributes the squared distance to its plane (unit normal, not area-weighted) to its three
// vertices; each border edge contributes 100 x the squared distance to the plane through the edge
// perpendicular to its face, to both of its endpoints.
//
// Contraction-proof (util/fp.hpp): every product an addition consumes is either exact or rounded by
// fp::mul, so each value is the same on every build. Exact: coordinate differences are integers below
// 2^16, so the face normal's cross products are integers below 2^33 and the border plane's (a
// difference times a face normal) below 2^50, all exact in a double.
#pragma once

#include <cmath>

#include "pmtok/types.hpp"
#include "util/fp.hpp"

namespace pmtok {

struct Quadric {
    // Upper triangle of the symmetric 4x4 matrix [n d]^T [n d]: xx xy xz xw yy yz yw zz zw ww.
    double m[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};

    static Quadric plane(const Vec3& n, double d, double weight = 1) {
        Quadric q;
        const double v[4] = {n[0], n[1], n[2], d};
        int k = 0;
        for (int i = 0; i < 4; ++i)
            for (int j = i; j < 4; ++j) q.m[k++] = fp::mul(weight * v[i], v[j]);
        return q;
    }
    Quadric& operator+=(const Quadric& o) {
        for (int i = 0; i < 10; ++i) m[i] += o.m[i];
        return *this;
    }
    friend Quadric operator+(Quadric a, const Quadric& b) { return a += b; }

    double evaluate(double x, double y, double z) const {
        using fp::mul;  // the terms summed left to right, each rounded before it is added
        return mul(m[0] * x, x) + mul(2 * m[1] * x, y) + mul(2 * m[2] * x, z) + mul(2 * m[3], x) + mul(m[4] * y, y) +
               mul(2 * m[5] * y, z) + mul(2 * m[6], y) + mul(m[7] * z, z) + mul(2 * m[8], z) + m[9];
    }
    double evaluate(const GridPoint& p) const { return evaluate(p[0], p[1], p[2]); }
};

inline Vec3 sub(const GridPoint& a, const GridPoint& b) {
    return {double(a[0]) - b[0], double(a[1]) - b[1], double(a[2]) - b[2]};
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double dot(const Vec3& a, const GridPoint& p) {
    return fp::mul(a[0], p[0]) + fp::mul(a[1], p[1]) + fp::mul(a[2], p[2]);
}
inline double norm(const Vec3& n) { return std::sqrt(fp::mul(n[0], n[0]) + fp::mul(n[1], n[1]) + fp::mul(n[2], n[2])); }

// The plane quadric of face (p, q, r) — CGAL takes the normal (q - p) x (r - p) with p its
// halfedge's target; any rotation gives the same plane. Zero-area faces contribute nothing.
inline Quadric face_quadric(const GridPoint& p, const GridPoint& q, const GridPoint& r) {
    Vec3 n = cross(sub(q, p), sub(r, p));
    const double len = norm(n);
    if (len == 0) return {};
    for (double& c : n) c /= len;
    return Quadric::plane(n, -dot(n, p));
}

// The border quadric of the edge a -> b of face (a, b, c), weight 100 as in CGAL.
inline Quadric border_quadric(const GridPoint& a, const GridPoint& b, const GridPoint& c) {
    const Vec3 face_normal = cross(sub(c, b), sub(a, b));
    Vec3 n = cross(sub(b, a), face_normal);
    const double len = norm(n);
    if (len == 0) return {};
    for (double& x : n) x /= len;
    return Quadric::plane(n, -dot(n, b), 100);
}

}  // namespace pmtok
