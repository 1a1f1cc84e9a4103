#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "generators.hpp"
#include "pmtok/pipeline.hpp"
#include "pmtok/prepare.hpp"

using namespace pmtok;

namespace {

// Repaired meshes must be valid and must round-trip through tokens exactly.
void expect_usable(const Prepared& p) {
    ASSERT_TRUE(p.accepted()) << to_string(p.rejection) << ": " << p.detail;
    EXPECT_EQ(check_oriented_manifold(p.mesh), Rejection::none);
    const ProgressiveMesh pm = simplify(p.mesh);
    const std::vector<Token> tokens = serialize(pm, Vocabulary::reference(p.mesh.bins));
    const VerifyResult v = verify_roundtrip(tokens, Vocabulary::reference(p.mesh.bins), p.mesh);
    EXPECT_TRUE(v.exact) << v.problem;
}

PrepareOptions with_repair(double max = 0.5) {
    PrepareOptions o;
    o.repair = true;
    o.repair_method = RepairMethod::remove;  // these tests are about the removal method
    o.repair_max = max;
    return o;
}

}  // namespace

TEST(Repair, EdgeWithThreeFacesKeepsAConsistentPair) {
    Mesh m = gen::icosphere(1);
    const uint32_t fin = uint32_t(m.positions.size());
    const Triangle f0 = m.faces[0];
    m.positions.push_back({0, 0, 0});  // a fin inside the sphere on the edge f0[0]-f0[1]
    m.faces.push_back({f0[0], f0[1], fin});
    EXPECT_EQ(prepare(m).rejection, Rejection::non_manifold_edge);
    const Prepared p = prepare(m, with_repair());
    EXPECT_EQ(p.report.faces_removed_by_repair, 1u);
    EXPECT_EQ(p.mesh.faces.size(), 80u);
    expect_usable(p);
}

TEST(Repair, BowTieKeepsTheLargestFan) {
    Mesh m = gen::octahedron();
    const uint32_t a = uint32_t(m.positions.size());
    m.positions.push_back({2, 0.5, 0});
    m.positions.push_back({2, -0.5, 0.2});
    m.faces.push_back({0, a, a + 1});  // touches the octahedron only at vertex 0 (+x)
    EXPECT_EQ(prepare(m).rejection, Rejection::non_manifold_vertex);
    const Prepared p = prepare(m, with_repair());
    EXPECT_EQ(p.report.faces_removed_by_repair, 1u);
    EXPECT_EQ(p.mesh.faces.size(), 8u);
    EXPECT_EQ(p.report.unreferenced_vertices, 2u);
    expect_usable(p);
}

TEST(Repair, MoebiusStripLosesTheFacesThatBreakOrientation) {
    const Mesh m = gen::moebius(16);
    EXPECT_EQ(prepare(m).rejection, Rejection::non_orientable);
    const Prepared p = prepare(m, with_repair());
    EXPECT_GE(p.report.faces_removed_by_repair, 1u);
    EXPECT_LE(p.report.faces_removed_by_repair, 2u);
    expect_usable(p);
}

TEST(Repair, RefusedWhenItWouldRemoveTooMuch) {
    Mesh m = gen::octahedron();
    const uint32_t a = uint32_t(m.positions.size());
    m.positions.push_back({2, 0.5, 0});
    m.positions.push_back({2, -0.5, 0.2});
    m.faces.push_back({0, a, a + 1});
    const Prepared p = prepare(m, with_repair(0.05));  // 1 of 9 faces is more than 5%
    EXPECT_EQ(p.rejection, Rejection::non_manifold_vertex);
    EXPECT_NE(p.detail.find("repair would remove 1 of 9"), std::string::npos) << p.detail;
}

TEST(Repair, CleanMeshesAreUntouched) {
    const Prepared plain = prepare(gen::torus(10, 6));
    const Prepared repaired = prepare(gen::torus(10, 6), with_repair());
    EXPECT_EQ(repaired.report.faces_removed_by_repair, 0u);
    EXPECT_EQ(repaired.mesh.faces, plain.mesh.faces);
    EXPECT_EQ(repaired.mesh.positions, plain.mesh.positions);
}

TEST(Augment, VariantZeroIsTheOriginalAndDrawsAreInBounds) {
    EXPECT_TRUE(random_augmentation(7, 42, 0).is_identity());
    std::set<int> turns;
    for (uint32_t v = 1; v < 2000; ++v) {
        const Augmentation a = random_augmentation(7, 42, v);
        turns.insert(a.quarter_turns);
        ASSERT_GE(a.quarter_turns, 0);
        ASSERT_LE(a.quarter_turns, 3);
        ASSERT_GE(a.scale, 0.9);
        ASSERT_LE(a.scale, 1.1);
        for (double s : a.shift) {
            ASSERT_GE(s, -0.1);
            ASSERT_LE(s, 0.1);
        }
    }
    EXPECT_EQ(turns.size(), 4u);
}

TEST(Augment, ReproduciblePerInputAndVariant) {
    const Augmentation a = random_augmentation(1, 2, 3), b = random_augmentation(1, 2, 3);
    EXPECT_EQ(a.quarter_turns, b.quarter_turns);
    EXPECT_EQ(a.scale, b.scale);
    EXPECT_EQ(a.shift, b.shift);
    const Augmentation other_variant = random_augmentation(1, 2, 4), other_key = random_augmentation(1, 3, 3),
                       other_seed = random_augmentation(2, 2, 3);
    EXPECT_NE(a.scale, other_variant.scale);
    EXPECT_NE(a.scale, other_key.scale);
    EXPECT_NE(a.scale, other_seed.scale);
    // Pinned: datasets made with one pmtok version must be reproducible with the next.
    EXPECT_EQ(a.quarter_turns, 0);
    EXPECT_DOUBLE_EQ(a.scale, 0.98639201641656626);
    EXPECT_DOUBLE_EQ(a.shift[0], -0.05123645641745183);
}

TEST(Augment, TransformIsExactQuarterTurnsScaleThenShift) {
    Mesh m{{{1, 2, 3}}, {}};
    augment(m, Augmentation{1, 1.0, {0, 0, 0}});
    EXPECT_EQ(m.positions[0], (Vec3{3, 2, -1}));
    augment(m, Augmentation{3, 2.0, {0.5, 0, 0}});
    EXPECT_EQ(m.positions[0], (Vec3{2.5, 4, 6}));
}

TEST(Augment, PrepareAppliesItBetweenNormalizationAndQuantization) {
    const Mesh sphere = gen::icosphere(2);
    PrepareOptions o;
    o.augmentation = Augmentation{0, 1.1, {0.1, 0, 0}};  // pushes the +x side past the grid: clamped
    const Prepared p = prepare(sphere, o), plain = prepare(sphere);
    ASSERT_TRUE(p.accepted()) << p.detail;
    auto count_x = [](const Prepared& q, uint16_t x) {
        size_t n = 0;
        for (const GridPoint& g : q.mesh.positions) n += g[0] == x;
        return n;
    };
    EXPECT_GT(count_x(p, 127), count_x(plain, 127));  // x up to 1.2: a cap of the sphere is clamped
    EXPECT_EQ(count_x(p, 0), count_x(plain, 0));      // -1.1 + 0.1 = -1: the -x pole stays in cell 0
    o.augmentation = Augmentation{2, 1.0, {0, 0, 0}};
    const Prepared turned = prepare(sphere, o);
    ASSERT_TRUE(turned.accepted());
    EXPECT_EQ(turned.mesh.faces.size(), prepare(sphere).mesh.faces.size());
}

TEST(Augment, EncodeMeshTakesTheAugmentation) {
    EncodeOptions o;
    o.augmentation = random_augmentation(3, 4, 1);
    const EncodeResult augmented = encode_mesh(gen::icosphere(2), o);
    ASSERT_TRUE(augmented.accepted());
    PrepareOptions p;
    p.augmentation = o.augmentation;
    EXPECT_EQ(augmented.prepared.mesh.positions, prepare(gen::icosphere(2), p).mesh.positions);
    EXPECT_NE(augmented.tokens, encode_mesh(gen::icosphere(2)).tokens);
}
