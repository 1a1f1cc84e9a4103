#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "generators.hpp"
#include "test_support.hpp"
#include "pmtok/error.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/progressive.hpp"

using namespace pmtok;

namespace {

Mesh triangle_soup(const Mesh& m) {  // every face gets its own three vertices
    Mesh out;
    for (const Triangle& f : m.faces) {
        const uint32_t b = uint32_t(out.positions.size());
        for (uint32_t v : f) out.positions.push_back(m.positions[v]);
        out.faces.push_back({b, b + 1, b + 2});
    }
    return out;
}

}  // namespace

TEST(Quantize, CoordinateFormulaAndClamping) {
    EXPECT_EQ(quantize_coordinate(-1.0, 128), 0);
    EXPECT_EQ(quantize_coordinate(1.0, 128), 127);  // the bounding-box maximum lands in the last cell
    EXPECT_EQ(quantize_coordinate(0.0, 128), 64);
    EXPECT_EQ(quantize_coordinate(-0.0, 128), 64);
    EXPECT_EQ(quantize_coordinate(-1.5, 128), 0);
    EXPECT_EQ(quantize_coordinate(std::nextafter(-1.0 + 2.0 / 128, 0.0), 128), 1);
    EXPECT_EQ(quantize_coordinate(-1.0 + 2.0 / 128, 128), 1);
    EXPECT_EQ(quantize_coordinate(std::nextafter(-1.0 + 2.0 / 128, -2.0), 128), 0);
    EXPECT_EQ(quantize_coordinate(1.0, 65531), 65530);
    EXPECT_EQ(quantize_coordinate(0.99, 2), 1);
    EXPECT_DOUBLE_EQ(dequantize_coordinate(0, 128), -1 + 1.0 / 128);
    EXPECT_DOUBLE_EQ(dequantize_coordinate(127, 128), 1 - 1.0 / 128);
    for (uint16_t q = 0; q < 128; ++q) EXPECT_EQ(quantize_coordinate(dequantize_coordinate(q, 128), 128), q);
}

TEST(Quantize, NormalizeCentersAndScalesLargestExtent) {
    Mesh m{{{0, 0, 0}, {4, 1, 0}, {0, 2, 3}}, {{0, 1, 2}}};
    normalize(m, Bounds{{0, 0, 0}, {4, 2, 3}});
    EXPECT_DOUBLE_EQ(m.positions[0][0], -1);
    EXPECT_DOUBLE_EQ(m.positions[1][0], 1);
    EXPECT_DOUBLE_EQ(m.positions[1][1], 0);
    EXPECT_DOUBLE_EQ(m.positions[2][1], 0.5);
    EXPECT_DOUBLE_EQ(m.positions[2][2], 0.75);
}

TEST(Quantize, FlatAxisGoesToTheMiddleCell) {
    Mesh g = gen::grid(4);
    for (Vec3& p : g.positions) p[1] = 7.25;  // perfectly flat in y
    const Prepared p = prepare(g, {128});
    ASSERT_TRUE(p.accepted()) << p.detail;
    for (const GridPoint& q : p.mesh.positions) EXPECT_EQ(q[1], 64);
    EXPECT_EQ(p.mesh.positions.size(), 25u);
}

TEST(Quantize, BinsOutOfRangeThrow) {
    EXPECT_THROW(prepare(gen::octahedron(), {1}), Error);
    EXPECT_THROW(prepare(gen::octahedron(), {65532}), Error);
    EXPECT_NO_THROW(prepare(gen::octahedron(), {65531}));
    EXPECT_NO_THROW(prepare(gen::octahedron(), {2}));
}

// clean() takes a mesh already on a grid: the grid must be a valid one and hold every position.
TEST(Clean, AMeshOffItsGridIsAnInvalidArgument) {
    QuantizedMesh m = prepare(gen::octahedron(), {16}).mesh;
    ASSERT_TRUE(clean(m).accepted());
    auto expect_invalid = [](const QuantizedMesh& bad, const std::string& reason) {
        pmtok::testing::expect_error([&] { clean(bad); }, ErrorKind::invalid_argument, reason);
    };
    QuantizedMesh no_grid = m;
    no_grid.bins = 0;
    expect_invalid(no_grid, "bins must be in [2, 65531], got 0");
    QuantizedMesh outside = m;
    outside.positions[2][0] = 16;
    expect_invalid(outside, "vertex 2 has coordinate 16, outside the grid of 16 bins");
}

TEST(Prepare, OctahedronIsAcceptedWithItsTopology) {
    const Prepared p = prepare(gen::octahedron());
    ASSERT_TRUE(p.accepted()) << p.detail;
    EXPECT_EQ(p.mesh.positions.size(), 6u);
    EXPECT_EQ(p.mesh.faces.size(), 8u);
    EXPECT_EQ(p.report.components, 1u);
    EXPECT_EQ(p.report.boundary_loops, 0u);
    EXPECT_EQ(p.report.euler_characteristic, 2);
    EXPECT_EQ(p.report.faces_flipped, 0u);
    EXPECT_EQ(check_oriented_manifold(p.mesh), Rejection::none);
}

TEST(Prepare, TopologyReportOfTorusGridAndComponents) {
    const Prepared t = prepare(gen::torus(12, 8));
    ASSERT_TRUE(t.accepted()) << t.detail;
    EXPECT_EQ(t.report.euler_characteristic, 0);
    EXPECT_EQ(t.report.boundary_loops, 0u);
    const Prepared g = prepare(gen::grid(5));
    ASSERT_TRUE(g.accepted());
    EXPECT_EQ(g.report.boundary_loops, 1u);
    EXPECT_EQ(g.report.boundary_edges, 20u);
    EXPECT_EQ(g.report.euler_characteristic, 1);
    const Prepared two = prepare(gen::combine(gen::octahedron(), gen::grid(3), {3, 0, 0}));
    ASSERT_TRUE(two.accepted());
    EXPECT_EQ(two.report.components, 2u);
    EXPECT_EQ(two.report.euler_characteristic, 3);
    EXPECT_EQ(two.report.boundary_loops, 1u);
}

TEST(Clean, MergesVerticesOfASoup) {
    const Prepared p = prepare(triangle_soup(gen::octahedron()));
    ASSERT_TRUE(p.accepted()) << p.detail;
    EXPECT_EQ(p.report.vertices_in, 24u);
    EXPECT_EQ(p.report.vertices_merged, 18u);
    EXPECT_EQ(p.mesh.positions.size(), 6u);
    EXPECT_EQ(p.report.unreferenced_vertices, 0u);
}

TEST(Clean, DropsFacesThatBecomeDegenerate) {
    Mesh m = gen::octahedron();
    // A sliver whose two extra corners fall into the cell of vertex 0.
    m.positions.push_back({1 - 1e-6, 1e-6, 0});
    m.positions.push_back({1 - 1e-6, 0, 1e-6});
    m.faces.push_back({0, 6, 7});
    const Prepared p = prepare(m);
    ASSERT_TRUE(p.accepted()) << p.detail;
    EXPECT_EQ(p.report.degenerate_faces, 1u);
    EXPECT_EQ(p.report.vertices_merged, 2u);
    EXPECT_EQ(p.mesh.faces.size(), 8u);
}

TEST(Clean, DropsExactAndReversedDuplicates) {
    Mesh m = gen::octahedron();
    m.faces.push_back({2, 4, 0});  // the first face, rotated: an exact duplicate
    m.faces.push_back({4, 1, 2});  // the second face, reversed
    const Prepared p = prepare(m);
    ASSERT_TRUE(p.accepted()) << p.detail;
    EXPECT_EQ(p.report.duplicate_faces, 1u);
    EXPECT_EQ(p.report.opposite_faces, 1u);
    EXPECT_EQ(p.mesh.faces.size(), 8u);
    EXPECT_EQ(p.report.faces_flipped, 0u);
}

TEST(Clean, UnreferencedVerticesAreDroppedAndDoNotMoveTheGrid) {
    Mesh m = gen::octahedron();
    const Prepared plain = prepare(m);
    m.positions.push_back({100, 100, 100});
    const Prepared p = prepare(m);
    ASSERT_TRUE(p.accepted());
    EXPECT_EQ(p.report.unreferenced_vertices, 1u);
    EXPECT_EQ(p.mesh.positions, plain.mesh.positions);
}

TEST(Clean, FlipsTheMinorityToMakeOrientationConsistent) {
    const Mesh ref = gen::octahedron();
    const Prepared original = prepare(ref);
    Mesh m = ref;
    std::swap(m.faces[1][1], m.faces[1][2]);
    std::swap(m.faces[6][1], m.faces[6][2]);
    const Prepared p = prepare(m);
    ASSERT_TRUE(p.accepted()) << p.detail;
    EXPECT_EQ(p.report.faces_flipped, 2u);
    EXPECT_EQ(p.mesh.faces, original.mesh.faces);  // the majority (original) orientation is kept

    Mesh most = ref;  // six of eight reversed: the reversed orientation is now the majority
    for (int f = 0; f < 6; ++f) std::swap(most.faces[f][1], most.faces[f][2]);
    const Prepared q = prepare(most);
    ASSERT_TRUE(q.accepted());
    EXPECT_EQ(q.report.faces_flipped, 2u);
    QuantizedMesh reversed = original.mesh;
    for (Triangle& f : reversed.faces) std::swap(f[1], f[2]);
    EXPECT_TRUE(same_mesh(q.mesh, reversed));
    EXPECT_FALSE(same_mesh(q.mesh, original.mesh));
}

TEST(Reject, Empty) {
    EXPECT_EQ(prepare(Mesh{}).rejection, Rejection::empty);
    Mesh tiny{{{0, 0, 0}, {1e-9, 0, 0}, {0, 1e-9, 0}, {1, 1, 1}, {1 + 1e-9, 1, 1}, {1, 1 + 1e-9, 1}},
              {{0, 1, 2}, {3, 4, 5}}};
    const Prepared p = prepare(tiny);
    EXPECT_EQ(p.rejection, Rejection::empty);
    EXPECT_EQ(p.report.degenerate_faces, 2u);
}

TEST(Reject, NonFinite) {
    Mesh m = gen::octahedron();
    m.positions[3][1] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(prepare(m).rejection, Rejection::non_finite);
    m.positions[3][1] = std::numeric_limits<double>::infinity();
    EXPECT_EQ(prepare(m).rejection, Rejection::non_finite);
    Mesh unreferenced = gen::octahedron();  // a NaN nobody uses is harmless
    unreferenced.positions.push_back({NAN, 0, 0});
    EXPECT_TRUE(prepare(unreferenced).accepted());
}

TEST(Reject, DegenerateBounds) {
    Mesh m{{{2, 2, 2}, {2, 2, 2}, {2, 2, 2}}, {{0, 1, 2}}};
    const Prepared p = prepare(m);
    EXPECT_EQ(p.rejection, Rejection::degenerate_bounds);
    EXPECT_FALSE(p.detail.empty());
    Mesh huge{{{-1e308, 0, 0}, {1e308, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
    EXPECT_EQ(prepare(huge).rejection, Rejection::degenerate_bounds);
}

TEST(Reject, NonManifoldEdge) {
    Mesh m{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}};
    const Prepared p = prepare(m);
    EXPECT_EQ(p.rejection, Rejection::non_manifold_edge);
    EXPECT_NE(p.detail.find("3 faces"), std::string::npos) << p.detail;
}

TEST(Reject, NonManifoldVertex) {
    Mesh bowtie{{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0.5}, {-1, -1, 0.5}}, {{0, 1, 2}, {0, 3, 4}}};
    EXPECT_EQ(prepare(bowtie).rejection, Rejection::non_manifold_vertex);
    // Two closed cones touching at the apex: every edge has two faces, but the apex has two fans.
    Mesh cones = gen::combine(gen::octahedron(), gen::octahedron(), {2, 0, 0});
    for (Triangle& f : cones.faces)
        for (uint32_t& v : f)
            if (v == 6 + 1) v = 0;  // the second octahedron's -x vertex becomes the first one's +x
    EXPECT_EQ(prepare(cones).rejection, Rejection::non_manifold_vertex);
}

TEST(Reject, NonOrientable) {
    const Prepared p = prepare(gen::moebius(12));
    EXPECT_EQ(p.rejection, Rejection::non_orientable);
    EXPECT_FALSE(p.detail.empty());
}

TEST(Check, DetectsEachProblem) {
    const Prepared p = prepare(gen::octahedron());
    QuantizedMesh m = p.mesh;
    EXPECT_EQ(check_oriented_manifold(m), Rejection::none);
    QuantizedMesh flipped = m;
    std::swap(flipped.faces[0][1], flipped.faces[0][2]);
    EXPECT_EQ(check_oriented_manifold(flipped), Rejection::non_orientable);
    QuantizedMesh dup = m;
    dup.positions[1] = dup.positions[0];
    EXPECT_NE(check_oriented_manifold(dup), Rejection::none);
    QuantizedMesh bad = m;
    bad.faces[0][0] = 99;
    EXPECT_THROW(check_oriented_manifold(bad), Error);
}
