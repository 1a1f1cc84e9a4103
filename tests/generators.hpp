// Small procedural meshes for tests and benchmarks.
#pragma once

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "pmtok/types.hpp"

namespace pmtok::gen {

inline Mesh tetrahedron() {
    return {{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}, {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}}};
}

inline Mesh octahedron() {
    return {{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
            {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}}};
}

// Icosahedron subdivided `levels` times, projected on the unit sphere: 20 * 4^levels faces.
inline Mesh icosphere(int levels) {
    const double t = (1 + std::sqrt(5.0)) / 2;
    Mesh m;
    m.positions = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                   {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
    m.faces = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
               {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
               {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int level = 0; level < levels; ++level) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto midpoint = [&](uint32_t a, uint32_t b) {
            auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            const Vec3 &p = m.positions[a], &q = m.positions[b];
            m.positions.push_back({(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2});
            return mid[key] = uint32_t(m.positions.size() - 1);
        };
        std::vector<Triangle> next;
        for (const Triangle& f : m.faces) {
            const uint32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
            next.push_back({f[0], a, c});
            next.push_back({f[1], b, a});
            next.push_back({f[2], c, b});
            next.push_back({a, b, c});
        }
        m.faces.swap(next);
    }
    for (Vec3& p : m.positions) {
        const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
        for (double& c : p) c /= len;
    }
    return m;
}

// Quad (i, j) of an ni x nj grid as two triangles, row by row; id(i, j) numbers the grid's vertices.
template <typename Id>
void add_quads(Mesh& m, int ni, int nj, Id&& id) {
    for (int i = 0; i < ni; ++i)
        for (int j = 0; j < nj; ++j) {
            m.faces.push_back({id(i, j), id(i, j + 1), id(i + 1, j)});
            m.faces.push_back({id(i + 1, j), id(i, j + 1), id(i + 1, j + 1)});
        }
}

// A torus with nu x nv quads split in two: 2 nu nv faces, genus 1.
inline Mesh torus(int nu, int nv, double R = 1.0, double r = 0.4) {
    Mesh m;
    const double pi = std::acos(-1.0);
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double u = 2 * pi * i / nu, v = 2 * pi * j / nv;
            m.positions.push_back(
                {(R + r * std::cos(v)) * std::cos(u), r * std::sin(v), (R + r * std::cos(v)) * std::sin(u)});
        }
    auto id = [&](int i, int j) { return uint32_t(((i + nu) % nu) * nv + (j + nv) % nv); };
    add_quads(m, nu, nv, id);
    return m;
}

// A height-field patch of n x n quads (an open disk), gently curved so no face is flat-degenerate.
inline Mesh grid(int n) {
    Mesh m;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
            const double x = double(i) / n, z = double(j) / n;
            m.positions.push_back({x, 0.2 * std::sin(3 * x) * std::cos(2 * z), z});
        }
    auto id = [&](int i, int j) { return uint32_t(i * (n + 1) + j); };
    add_quads(m, n, n, id);
    return m;
}

// A flat n x n grid at integer positions: every interior collapse costs exactly 0, so the order is
// decided by ties alone.
inline Mesh flat_grid(int n) {
    Mesh m;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) m.positions.push_back({double(i), 0, double(j)});
    auto id = [&](int i, int j) { return uint32_t(i * (n + 1) + j); };
    add_quads(m, n, n, id);
    return m;
}

// A fan of k triangles around a centre vertex, open (a boundary vertex at the centre).
inline Mesh open_fan(int k) {
    Mesh m;
    const double pi = std::acos(-1.0);
    m.positions.push_back({0, 0, 0});
    for (int i = 0; i <= k; ++i) {
        const double a = pi * 1.5 * i / k;
        m.positions.push_back({std::cos(a), 0.1 * i, std::sin(a)});
    }
    for (int i = 0; i < k; ++i) m.faces.push_back({0, uint32_t(i + 1), uint32_t(i + 2)});
    return m;
}

// A Moebius strip of 2n faces: two rows of vertices glued with a half twist (non-orientable).
inline Mesh moebius(int n) {
    Mesh m;
    const double pi = std::acos(-1.0);
    for (int i = 0; i < n; ++i) {
        const double u = 2 * pi * i / n;
        for (double w : {-0.3, 0.3}) {
            const double r = 1 + w * std::cos(u / 2);
            m.positions.push_back({r * std::cos(u), w * std::sin(u / 2), r * std::sin(u)});
        }
    }
    for (int i = 0; i < n; ++i) {
        const uint32_t a = 2 * i, b = 2 * i + 1;
        uint32_t c = 2 * ((i + 1) % n), d = c + 1;
        if (i == n - 1) std::swap(c, d);  // the twist
        m.faces.push_back({a, b, c});
        m.faces.push_back({c, b, d});
    }
    return m;
}

// `b` appended to `a`, moved by `offset`.
inline Mesh combine(Mesh a, const Mesh& b, const Vec3& offset) {
    const uint32_t base = uint32_t(a.positions.size());
    for (const Vec3& p : b.positions) a.positions.push_back({p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]});
    for (const Triangle& f : b.faces) a.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
    return a;
}

}  // namespace pmtok::gen
