// The cut repair (RepairMethod::cut): crafted non-manifold meshes, each with an exact expected result.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "generators.hpp"
#include "mesh_checks.hpp"
#include "pmtok/pipeline.hpp"
#include "pmtok/prepare.hpp"

using namespace pmtok;

namespace {

PrepareOptions cut_repair(uint32_t bins = 128) {
    PrepareOptions o(bins);
    o.repair = true;
    o.repair_method = RepairMethod::cut;
    o.repair_max = 0.5;
    return o;
}

QuantizedMesh on_grid(uint32_t bins, std::vector<GridPoint> positions, std::vector<Triangle> faces) {
    QuantizedMesh m;
    m.bins = bins;
    m.positions = std::move(positions);
    m.faces = std::move(faces);
    return m;
}

int chebyshev(const GridPoint& a, const GridPoint& b) {
    int d = 0;
    for (int i = 0; i < 3; ++i) d = std::max(d, std::abs(int(a[i]) - int(b[i])));
    return d;
}

// What every cut repair must give: an oriented manifold with unique positions that keeps every face
// and round-trips exactly; every input position is still there, and the others are the moved copies,
// each within the reported largest displacement of an input position.
void expect_cut(const Prepared& p, const std::vector<GridPoint>& input, size_t faces) {
    ASSERT_TRUE(p.accepted()) << to_string(p.rejection) << ": " << p.detail;
    EXPECT_EQ(check_oriented_manifold(p.mesh), Rejection::none);
    EXPECT_EQ(p.report.faces_removed_by_repair, 0u);
    EXPECT_EQ(p.mesh.faces.size(), faces);
    EXPECT_EQ(p.report.copies_moved, p.report.vertices_cut);
    EXPECT_LE(p.report.max_displacement, size_t(kMaxNudge));
    const std::set<GridPoint> in(input.begin(), input.end()), out(p.mesh.positions.begin(), p.mesh.positions.end());
    for (const GridPoint& g : in) EXPECT_TRUE(out.count(g)) << "an input position is gone";
    size_t moved = 0, far = 0;
    int largest = 0;
    for (const GridPoint& g : out) {
        if (in.count(g)) continue;
        int d = 1 << 20;
        for (const GridPoint& h : in) d = std::min(d, chebyshev(g, h));
        ++moved;
        far += d > 1;
        largest = std::max(largest, d);
    }
    EXPECT_EQ(moved, p.report.copies_moved);
    EXPECT_LE(far, p.report.copies_moved_far);  // another input position may be nearer than the original
    EXPECT_LE(size_t(largest), p.report.max_displacement);
    const ProgressiveMesh pm = simplify(p.mesh);
    const Vocabulary vocab = Vocabulary::reference(p.mesh.bins);
    const VerifyResult v = verify_roundtrip(serialize(pm, vocab), vocab, p.mesh);
    EXPECT_TRUE(v.exact) << v.problem;
}

}  // namespace

TEST(CutRepair, CrossingCardsSharingAnEdgeStayWhole) {
    // Card A in the plane y = 8, card B in x = 8; both are split along the shared edge a-b.
    const std::vector<GridPoint> pos = {{8, 8, 4}, {8, 8, 12}, {12, 8, 8}, {4, 8, 8}, {8, 12, 8}, {8, 4, 8}};
    const QuantizedMesh m = on_grid(16, pos, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {1, 0, 5}});
    EXPECT_EQ(clean(m).rejection, Rejection::non_manifold_edge);
    const Prepared p = clean(m, cut_repair());
    expect_cut(p, pos, 4);
    EXPECT_EQ(p.report.vertices_cut, 2u);
    EXPECT_EQ(p.report.max_displacement, 1u);
    EXPECT_EQ(p.report.components, 2u);
    // Card A keeps a and b; card B's copies move one cell within its own plane (x = 8), off A's.
    const std::vector<GridPoint> expected = {{8, 8, 4}, {8, 8, 12}, {12, 8, 8}, {4, 8, 8},
                                             {8, 7, 4}, {8, 7, 12}, {8, 12, 8}, {8, 4, 8}};
    EXPECT_EQ(p.mesh.positions, expected);
    const std::vector<Triangle> faces = {{0, 1, 2}, {1, 0, 3}, {4, 5, 6}, {5, 4, 7}};
    EXPECT_EQ(p.mesh.faces, faces);
}

TEST(CutRepair, ThreeFacesOnAnEdgeKeepTheFlatPair) {
    // f0 and f1 are one flat sheet (z = 8); f2 is a fin standing up on the same edge.
    const std::vector<GridPoint> pos = {{4, 8, 8}, {12, 8, 8}, {8, 12, 8}, {8, 4, 8}, {8, 8, 13}};
    const QuantizedMesh m = on_grid(16, pos, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
    const Prepared p = clean(m, cut_repair());
    expect_cut(p, pos, 3);
    EXPECT_EQ(p.report.vertices_cut, 2u);
    EXPECT_EQ(p.report.components, 2u);
    const std::vector<Triangle> faces = {{0, 1, 2}, {1, 0, 3}, {4, 5, 6}};
    EXPECT_EQ(p.mesh.faces, faces);
    // The fin's copies rise toward its apex.
    EXPECT_EQ(p.mesh.positions[4], (GridPoint{4, 8, 9}));
    EXPECT_EQ(p.mesh.positions[5], (GridPoint{12, 8, 9}));
}

TEST(CutRepair, FinOnAClosedSurfaceLosesNoFace) {
    Mesh m = gen::icosphere(1);
    const uint32_t fin = uint32_t(m.positions.size());
    const Triangle f0 = m.faces[0];
    m.positions.push_back({0, 0, 0});  // a fin inside the sphere on the edge f0[0]-f0[1]
    m.faces.push_back({f0[0], f0[1], fin});
    const Prepared p = prepare(m, cut_repair());
    ASSERT_TRUE(p.accepted()) << p.detail;
    EXPECT_EQ(p.report.faces_out, 81u);
    EXPECT_EQ(p.report.faces_removed_by_repair, 0u);
    EXPECT_EQ(p.report.vertices_cut, 2u);
    EXPECT_EQ(p.report.components, 2u);
    EXPECT_EQ(p.report.max_displacement, 1u);
}

TEST(CutRepair, BowTieGetsASecondVertex) {
    const std::vector<GridPoint> pos = {{8, 8, 8}, {4, 4, 8}, {12, 4, 8}, {12, 12, 8}, {4, 12, 8}};
    const QuantizedMesh m = on_grid(16, pos, {{0, 1, 2}, {0, 3, 4}});
    EXPECT_EQ(clean(m).rejection, Rejection::non_manifold_vertex);
    const Prepared p = clean(m, cut_repair());
    expect_cut(p, pos, 2);
    EXPECT_EQ(p.report.vertices_cut, 1u);
    // The second fan's copy moves up, toward its own face and away from the first.
    EXPECT_EQ(p.mesh.positions[3], (GridPoint{8, 9, 8}));
}

TEST(CutRepair, TwoConesSharingAnApexSeparate) {
    // Open cones around the apex (8, 8, 8): one rises to y = 12, the other descends to y = 4.
    std::vector<GridPoint> pos = {{8, 8, 8}};
    std::vector<Triangle> faces;
    const GridPoint ring[4] = {{12, 0, 8}, {8, 0, 12}, {4, 0, 8}, {8, 0, 4}};
    for (uint16_t y : {12, 4}) {
        const uint32_t base = uint32_t(pos.size());
        for (GridPoint g : ring) pos.push_back({g[0], y, g[2]});
        for (uint32_t i = 0; i < 4; ++i)
            faces.push_back(y == 12 ? Triangle{0, base + (i + 1) % 4, base + i}
                                    : Triangle{0, base + i, base + (i + 1) % 4});
    }
    const QuantizedMesh m = on_grid(16, pos, faces);
    EXPECT_EQ(clean(m).rejection, Rejection::non_manifold_vertex);
    const Prepared p = clean(m, cut_repair());
    expect_cut(p, pos, 8);
    EXPECT_EQ(p.report.vertices_cut, 1u);
    EXPECT_EQ(p.report.components, 2u);
    EXPECT_EQ(p.mesh.positions[0], (GridPoint{8, 8, 8}));  // the upper cone keeps the apex
    EXPECT_EQ(p.mesh.positions[5], (GridPoint{8, 7, 8}));  // the lower one's moves down
}

TEST(CutRepair, MoebiusStripIsCutOpenIntoADisk) {
    const Mesh m = gen::moebius(16);
    const Prepared p = prepare(m, cut_repair());
    ASSERT_TRUE(p.accepted()) << p.detail;
    EXPECT_EQ(p.report.faces_out, m.faces.size());
    EXPECT_EQ(p.report.faces_removed_by_repair, 0u);
    EXPECT_EQ(p.report.vertices_cut, 2u);  // both ends of the one cut edge
    EXPECT_EQ(p.report.components, 1u);
    EXPECT_EQ(p.report.boundary_loops, 1u);
    EXPECT_EQ(p.report.euler_characteristic, 1);  // a disk
    EXPECT_EQ(check_oriented_manifold(p.mesh), Rejection::none);
}

TEST(CutRepair, PartsMergedByQuantizationArePairedAsInTheInput) {
    // Two sharp folds from separate parts whose hinges (0.0001 apart) fall into one grid cell. The
    // flattest pairing would join a face of each part; provenance keeps each fold whole.
    Mesh m;
    m.positions = {{0, 0, 0},      {0, 0, 1},      {1, 0.1, 0.5},  {1, -0.1, 0.5},    // part A
                   {0, 0.0001, 0}, {0, 0.0001, 1}, {-1, 0.1, 0.5}, {-1, -0.1, 0.5}};  // part B
    m.faces = {{0, 1, 2}, {1, 0, 3}, {4, 5, 6}, {5, 4, 7}};
    EXPECT_EQ(prepare(m).rejection, Rejection::non_manifold_edge);
    const Prepared p = prepare(m, cut_repair());
    ASSERT_TRUE(p.accepted()) << p.detail;
    EXPECT_EQ(p.report.faces_out, 4u);
    EXPECT_EQ(p.report.vertices_cut, 2u);
    ASSERT_EQ(p.report.components, 2u);
    // Each component has one apex of each part only: faces 0-1 and 2-3 stay glued.
    const std::vector<Triangle>& f = p.mesh.faces;
    auto shares_edge = [](const Triangle& a, const Triangle& b) {
        int common = 0;
        for (uint32_t x : a) common += std::count(b.begin(), b.end(), x) > 0;
        return common == 2;
    };
    EXPECT_TRUE(shares_edge(f[0], f[1]));
    EXPECT_TRUE(shares_edge(f[2], f[3]));
    EXPECT_FALSE(shares_edge(f[0], f[2]));
    EXPECT_FALSE(shares_edge(f[0], f[3]));
}

TEST(CutRepair, CrowdedCellsPushACopyFarther) {
    // A bow-tie at (32, 32, 32) whose 26 neighbouring cells are all taken by other triangles.
    std::vector<GridPoint> pos = {{32, 32, 32}, {28, 28, 32}, {36, 28, 32}, {36, 36, 32}, {28, 36, 32}};
    std::vector<Triangle> faces = {{0, 1, 2}, {0, 3, 4}};
    uint16_t i = 0;
    for (int x = -1; x <= 1; ++x)
        for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z) {
                if (x == 0 && y == 0 && z == 0) continue;
                const uint32_t b = uint32_t(pos.size());
                pos.push_back({uint16_t(32 + x), uint16_t(32 + y), uint16_t(32 + z)});
                pos.push_back({uint16_t(2 * i), 0, 60});
                pos.push_back({uint16_t(2 * i), 1, 60});
                faces.push_back({b, b + 1, b + 2});
                ++i;
            }
    const QuantizedMesh m = on_grid(64, pos, faces);
    const Prepared p = clean(m, cut_repair());
    expect_cut(p, pos, faces.size());
    EXPECT_EQ(p.report.vertices_cut, 1u);
    EXPECT_EQ(p.report.max_displacement, 2u);
    EXPECT_EQ(p.report.copies_moved_far, 1u);
    EXPECT_EQ(p.mesh.positions[3], (GridPoint{32, 34, 32}));  // straight up, toward its own face
}

TEST(CutRepair, ANudgeNeverFlipsOrFlattensAFace) {
    // The copy's face (p, q, r) is a sliver: straight up lies on q-r (flat), up-left crosses it (the
    // normal would flip), so the copy goes up-right.
    const std::vector<GridPoint> pos = {{8, 8, 8}, {6, 2, 8}, {10, 2, 8}, {4, 8, 8}, {12, 10, 8}};
    const QuantizedMesh m = on_grid(16, pos, {{0, 1, 2}, {0, 3, 4}});
    const Prepared p = clean(m, cut_repair());
    expect_cut(p, pos, 2);
    EXPECT_EQ(p.mesh.positions[3], (GridPoint{9, 9, 8}));
}

TEST(CutRepair, FallsBackToRemovalWhenNoCellQualifies) {
    // A bow-tie on a 2-bin grid whose 8 cells are all taken, so the copy has nowhere to go.
    const std::vector<GridPoint> pos = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1},
                                        {1, 1, 1}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};
    const QuantizedMesh m = on_grid(2, pos, {{0, 1, 2}, {0, 3, 4}, {5, 6, 7}});
    PrepareOptions o = cut_repair(2);
    const Prepared p = clean(m, o);
    ASSERT_TRUE(p.accepted()) << p.detail;
    EXPECT_EQ(p.report.vertices_cut, 0u);
    EXPECT_EQ(p.report.faces_removed_by_repair, 1u);
    EXPECT_EQ(p.report.faces_out, 2u);
}

TEST(CutRepair, RemovalStaysAvailableAndUnchanged) {
    Mesh m = gen::octahedron();
    const uint32_t a = uint32_t(m.positions.size());
    m.positions.push_back({2, 0.5, 0});
    m.positions.push_back({2, -0.5, 0.2});
    m.faces.push_back({0, a, a + 1});
    PrepareOptions o = cut_repair();
    o.repair_method = RepairMethod::remove;
    const Prepared removed = prepare(m, o);
    ASSERT_TRUE(removed.accepted());
    EXPECT_EQ(removed.report.faces_removed_by_repair, 1u);
    EXPECT_EQ(removed.report.vertices_cut, 0u);
    const Prepared cut = prepare(m, cut_repair());
    ASSERT_TRUE(cut.accepted());
    EXPECT_EQ(cut.report.faces_out, 9u);
    EXPECT_EQ(cut.report.vertices_cut, 1u);
}

TEST(CutRepair, CleanMeshesAreUntouched) {
    for (const Mesh& m : {gen::torus(10, 6), gen::icosphere(2), gen::open_fan(7)}) {
        const Prepared plain = prepare(m);
        const Prepared cut = prepare(m, cut_repair());
        EXPECT_EQ(cut.mesh.positions, plain.mesh.positions);
        EXPECT_EQ(cut.mesh.faces, plain.mesh.faces);
        EXPECT_EQ(cut.report.vertices_cut, 0u);
    }
}

TEST(CutRepair, MethodNames) {
    RepairMethod m = RepairMethod::remove;
    EXPECT_TRUE(parse_repair_method("cut", m));
    EXPECT_EQ(m, RepairMethod::cut);
    EXPECT_TRUE(parse_repair_method("remove", m));
    EXPECT_EQ(m, RepairMethod::remove);
    EXPECT_FALSE(parse_repair_method("glue", m));
    EXPECT_EQ(m, RepairMethod::remove);
    EXPECT_STREQ(to_string(RepairMethod::cut), "cut");
    EXPECT_EQ(PrepareOptions().repair_method, RepairMethod::cut);
}

// Random soups on a small grid (fixed seed): whatever the cut repair accepts is an oriented manifold
// with unique positions that round-trips exactly, every face that cleaning kept is either in the
// result or counted as removed, and no copy moved farther than the bound.
TEST(CutRepair, RandomSoupsGiveValidMeshesOrReasons) {
    uint64_t state = 12345;
    auto next = [&] {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return uint32_t(state >> 33);
    };
    size_t repaired = 0, lossless = 0;
    for (int round = 0; round < 400; ++round) {
        QuantizedMesh m;
        m.bins = 8 + next() % 24;
        const uint32_t nv = 6 + next() % 30, nf = 4 + next() % 60;
        for (uint32_t v = 0; v < nv; ++v)
            m.positions.push_back({uint16_t(next() % m.bins), uint16_t(next() % m.bins), uint16_t(next() % m.bins)});
        for (uint32_t f = 0; f < nf; ++f) m.faces.push_back({next() % nv, next() % nv, next() % nv});
        const Prepared plain = clean(m);
        const Prepared p = clean(m, cut_repair(m.bins));
        if (plain.accepted()) {
            EXPECT_EQ(p.mesh.faces, plain.mesh.faces);
            EXPECT_EQ(p.mesh.positions, plain.mesh.positions);
            continue;
        }
        if (!p.accepted()) {
            EXPECT_FALSE(p.detail.empty());
            continue;
        }
        ++repaired;
        const CleanReport& r = p.report;
        ASSERT_EQ(check_oriented_manifold(p.mesh), Rejection::none) << "round " << round;
        EXPECT_EQ(r.faces_out + r.faces_removed_by_repair,
                  r.faces_in - r.degenerate_faces - r.duplicate_faces - r.opposite_faces);
        EXPECT_LE(r.max_displacement, size_t(kMaxNudge));
        lossless += r.faces_removed_by_repair == 0;
        const Vocabulary vocab = Vocabulary::reference(p.mesh.bins);
        const VerifyResult v = verify_roundtrip(serialize(simplify(p.mesh), vocab), vocab, p.mesh);
        EXPECT_TRUE(v.exact) << "round " << round << ": " << v.problem;
    }
    std::cout << "random soups: " << repaired << " repaired by cutting, " << lossless << " without losing a face\n";
    EXPECT_GT(repaired, 100u);
}
