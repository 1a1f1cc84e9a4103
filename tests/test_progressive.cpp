#include <gtest/gtest.h>

#include "generators.hpp"
#include "mesh_checks.hpp"
#include "pmtok/error.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/io.hpp"
#include "pmtok/progressive.hpp"
#include "progressive/quadric.hpp"
#include "progressive/replay.hpp"
#include "util/flat_map.hpp"

#include <chrono>
#include <map>
#include <set>

using namespace pmtok;

namespace {

QuantizedMesh prepared(const Mesh& m, uint32_t bins = 128) {
    const Prepared p = prepare(m, {bins});
    EXPECT_TRUE(p.accepted()) << p.detail;
    return p.mesh;
}

using I3 = std::array<int64_t, 3>;
I3 normal(const std::vector<GridPoint>& pos, const Triangle& f) {
    I3 u, v;
    for (int a = 0; a < 3; ++a)
        u[a] = int64_t(pos[f[1]][a]) - pos[f[0]][a], v[a] = int64_t(pos[f[2]][a]) - pos[f[0]][a];
    return {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
}
__int128 dot(const I3& a, const I3& b) { return __int128(a[0]) * b[0] + __int128(a[1]) * b[1] + __int128(a[2]) * b[2]; }

// Every property the progressive mesh promises, checked level by level.
void expect_valid_progressive(const QuantizedMesh& input, Engine engine, size_t topology_samples = 8) {
    const ProgressiveMesh pm = simplify(input, engine);
    ASSERT_EQ(pm.base.positions.size() + pm.splits.size(), input.positions.size());
    const auto topology = checks::component_topology(input);
    LodCursor cursor(pm);
    const size_t n = cursor.levels();
    const size_t every = std::max<size_t>(1, n / topology_samples);
    for (size_t k = 0;; ++k) {
        const QuantizedMesh level = cursor.mesh();
        std::string detail;
        ASSERT_EQ(check_oriented_manifold(level, &detail), Rejection::none) << "level " << k << ": " << detail;
        ASSERT_FALSE(checks::has_zero_area_face(level)) << "level " << k;
        if (k % every == 0 || k == n) {
            ASSERT_EQ(checks::component_topology(level), topology) << "level " << k;
        }
        if (k == n) break;
        // Refine, check that moved faces kept their side, coarsen back to the identical mesh, refine again.
        const std::vector<Triangle> before = cursor.faces();
        const std::vector<GridPoint> positions_before = cursor.positions();
        ASSERT_TRUE(cursor.refine());
        for (size_t f = 0; f < before.size(); ++f) {
            if (before[f] == cursor.faces()[f]) continue;
            ASSERT_GT(dot(normal(positions_before, before[f]), normal(cursor.positions(), cursor.faces()[f])), 0)
                << "split " << k << " flips face " << f;
        }
        ASSERT_TRUE(cursor.coarsen());
        ASSERT_EQ(cursor.faces(), before) << "coarsen after refine at level " << k;
        ASSERT_EQ(cursor.positions(), positions_before);
        ASSERT_TRUE(cursor.refine());
    }
    EXPECT_TRUE(same_mesh(cursor.mesh(), input)) << "the finest level is not the input";
    EXPECT_FALSE(cursor.refine());
    cursor.seek(0);
    EXPECT_TRUE(same_mesh(cursor.mesh(), pm.base));
}

size_t base_faces(const Mesh& m, Engine e) { return simplify(prepared(m), e).base.faces.size(); }

class EveryEngine : public ::testing::TestWithParam<Engine> {};

}  // namespace

TEST_P(EveryEngine, OctahedronEndsAsTetrahedron) {
    const ProgressiveMesh pm = simplify(prepared(gen::octahedron()), GetParam());
    EXPECT_EQ(pm.base.faces.size(), 4u);
    EXPECT_EQ(pm.splits.size(), 2u);
    for (const VSplit& s : pm.splits) EXPECT_FALSE(s.is_boundary());
}

TEST_P(EveryEngine, OpenFanEndsAsOneTriangle) {
    const ProgressiveMesh pm = simplify(prepared(gen::open_fan(6)), GetParam());
    EXPECT_EQ(pm.base.faces.size(), 1u);
    size_t boundary = 0;
    for (const VSplit& s : pm.splits) boundary += s.is_boundary();
    EXPECT_GT(boundary, 0u);
}

TEST_P(EveryEngine, TwoComponentsEndAsTetrahedronAndTriangle) {
    EXPECT_EQ(base_faces(gen::combine(gen::octahedron(), gen::open_fan(5), {3, 0, 0}), GetParam()), 5u);
}

TEST_P(EveryEngine, TorusCannotReachATetrahedron) {
    const ProgressiveMesh pm = simplify(prepared(gen::torus(12, 8)), GetParam());
    EXPECT_GT(pm.base.faces.size(), 4u);
    EXPECT_EQ(checks::component_topology(pm.base), (std::vector<checks::ComponentTopology>{{0, 0}}));
}

TEST_P(EveryEngine, ValidAtEveryLevelAndExact) {
    for (const Mesh& m : {gen::octahedron(), gen::icosphere(2), gen::torus(16, 10), gen::grid(8), gen::open_fan(9),
                          gen::open_fan(40),  // a centre of degree 40: corner blocks grow several times
                          gen::combine(gen::icosphere(1), gen::grid(4), {3, 0, 0})}) {
        SCOPED_TRACE(m.faces.size());
        expect_valid_progressive(prepared(m), GetParam());
    }
}

TEST_P(EveryEngine, SphereReachesTetrahedronAtHighResolution) {
    const ProgressiveMesh pm = simplify(prepared(gen::icosphere(3), 1024), GetParam());
    EXPECT_EQ(pm.base.faces.size(), 4u);
}

TEST_P(EveryEngine, ReportCountsTheCollapsesAndTimesThePhasesWithinTheCall) {
    const QuantizedMesh m = prepared(gen::icosphere(3), 1024);
    SimplifyReport report;
    report.collapses = 12345, report.setup_seconds = report.collapse_seconds = 1e9;  // must be reset
    const auto start = std::chrono::steady_clock::now();
    const ProgressiveMesh pm = simplify(m, GetParam(), &report);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(report.collapses, pm.splits.size());
    EXPECT_GT(report.setup_seconds, 0.0);
    EXPECT_GT(report.collapse_seconds, 0.0);
    EXPECT_LE(report.setup_seconds + report.collapse_seconds, elapsed);
}

INSTANTIATE_TEST_SUITE_P(Engines, EveryEngine, ::testing::Values(Engine::fast, Engine::cgal, Engine::reference),
                         [](const auto& p) { return std::string(to_string(p.param)); });

TEST(Engine, NamesRoundTrip) {
    EXPECT_EQ(engine_from_string("fast"), Engine::fast);
    EXPECT_EQ(engine_from_string("cgal"), Engine::cgal);
    EXPECT_EQ(engine_from_string("reference"), Engine::reference);
    EXPECT_THROW(engine_from_string("qem"), Error);
}

TEST(Simplify, RejectsANonManifoldInput) {
    QuantizedMesh m = prepared(gen::octahedron());
    std::swap(m.faces[0][1], m.faces[0][2]);
    EXPECT_THROW(simplify(m), Error);
    EXPECT_THROW(simplify(m, Engine::reference), Error);
}

// ---- the split rule on hand-made cases --------------------------------------------------------

namespace {
const GridPoint A{0, 0, 0}, B{10, 0, 0}, C{0, 10, 0}, D{0, 0, 10}, T{3, 3, 3};

QuantizedMesh triangle_abc() { return {128, {A, B, C}, {{0, 1, 2}}}; }
QuantizedMesh tetra() { return {128, {A, B, C, D}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}}; }

QuantizedMesh split_once(const QuantizedMesh& base, const VSplit& v) { return reconstruct(ProgressiveMesh{base, {v}}); }
}  // namespace

TEST(SplitRule, BoundaryEarWithNilLeft) {
    // s = A, l = nil, r = B: walking from the gap to B meets face (C, A, B): it stays; t is an ear.
    VSplit v{A, {}, B, T, false, true};
    const QuantizedMesh m = split_once(triangle_abc(), v);
    EXPECT_TRUE(same_mesh(m, QuantizedMesh{128, {A, B, C, T}, {{0, 1, 2}, {0, 3, 1}}}));
}

TEST(SplitRule, BoundaryNilRightMovesTheFace) {
    // s = A, l = B, r = nil: walking from B to the gap meets no face, so (A, B, C) moves to t.
    VSplit v{A, B, {}, T, true, false};
    const QuantizedMesh m = split_once(triangle_abc(), v);
    EXPECT_TRUE(same_mesh(m, QuantizedMesh{128, {A, B, C, T}, {{3, 1, 2}, {3, 0, 1}}}));
}

TEST(SplitRule, BoundaryAcrossTheGap) {
    // s = A, l = C, r = B on the single triangle: walk C -> B meets (C, A, B) which stays with s.
    VSplit v{A, C, B, T, true, true};
    const QuantizedMesh m = split_once(triangle_abc(), v);
    EXPECT_TRUE(same_mesh(m, QuantizedMesh{128, {A, B, C, T}, {{0, 1, 2}, {3, 0, 2}, {0, 3, 1}}}));
    EXPECT_EQ(check_oriented_manifold(m), Rejection::none);
}

TEST(SplitRule, InteriorSplitOfATetrahedron) {
    // Around A the ring is B -> C -> D (faces (B,A,C)... as oriented): split s = A between l = B, r = D.
    const QuantizedMesh base = tetra();
    VSplit v{A, B, D, T, true, true};
    const QuantizedMesh m = split_once(base, v);
    EXPECT_EQ(check_oriented_manifold(m), Rejection::none);
    EXPECT_EQ(m.faces.size(), 6u);
    // The new faces have exactly the promised orientation.
    QuantizedMesh expected_new{128, {A, B, C, D, T}, {{4, 0, 1}, {0, 4, 3}}};
    size_t found = 0;
    for (const Triangle& f : expected_new.faces)
        for (const Triangle& g : m.faces) {
            std::array<GridPoint, 3> a{expected_new.positions[f[0]], expected_new.positions[f[1]],
                                       expected_new.positions[f[2]]};
            std::array<GridPoint, 3> b{m.positions[g[0]], m.positions[g[1]], m.positions[g[2]]};
            for (int r = 0; r < 3; ++r) {
                if (a == b) ++found;
                std::rotate(b.begin(), b.begin() + 1, b.end());
            }
        }
    EXPECT_EQ(found, 2u);
}

TEST(LodCursor, RejectsInvalidSplitsAndLeavesTheMeshUnchanged) {
    const QuantizedMesh base = tetra();
    const GridPoint nowhere{50, 50, 50};
    struct Case {
        VSplit split;
        SplitError why;
    };
    const Case cases[] = {
        {{nowhere, B, C, T, true, true}, SplitError::s_not_vertex},
        {{A, nowhere, C, T, true, true}, SplitError::l_not_neighbor},
        {{A, B, nowhere, T, true, true}, SplitError::r_not_neighbor},
        {{A, B, B, T, true, true}, SplitError::l_equals_r},
        {{A, {}, {}, T, false, false}, SplitError::both_nil},
        {{A, {}, C, T, false, true}, SplitError::nil_at_interior},
        {{A, B, C, D, true, true}, SplitError::t_occupied},
    };
    for (const Case& c : cases) {
        LodCursor cursor(ProgressiveMesh{base, {c.split}});
        try {
            cursor.refine();
            ADD_FAILURE() << "accepted a split that should fail with " << to_string(c.why);
        } catch (const Error& e) {
            EXPECT_EQ(e.kind(), ErrorKind::invalid_sequence);
            EXPECT_NE(std::string(e.what()).find(to_string(c.why)), std::string::npos) << e.what();
        }
        EXPECT_EQ(cursor.level(), 0u);
        EXPECT_EQ(cursor.faces(), base.faces);
        EXPECT_EQ(cursor.positions(), base.positions);
    }
}

TEST(LodCursor, SeekMovesBothWays) {
    const QuantizedMesh input = prepared(gen::icosphere(2));
    const ProgressiveMesh pm = simplify(input);
    LodCursor cursor(pm);
    cursor.seek(pm.splits.size() / 2);
    const QuantizedMesh middle = cursor.mesh();
    EXPECT_EQ(middle.positions.size(), pm.base.positions.size() + pm.splits.size() / 2);
    cursor.seek(size_t(-1));
    EXPECT_TRUE(same_mesh(cursor.mesh(), input));
    cursor.seek(pm.splits.size() / 2);
    EXPECT_TRUE(same_mesh(cursor.mesh(), middle));
    EXPECT_TRUE(same_mesh(reconstruct(pm, pm.splits.size() / 2), middle));
}

// last_step() is all a viewer needs: M's faces with each step's moved corners set back to its s
// (and the faces it appended dropped) give every level exactly, and setting them to t goes forward.
TEST(LodCursor, LastStepsReplayEveryLevelByHand) {
    for (const Mesh& m : {gen::icosphere(2), gen::grid(6), gen::torus(8, 5)}) {
        const ProgressiveMesh pm = simplify(prepared(m));
        LodCursor cursor(pm);
        EXPECT_THROW(cursor.last_step(), Error);
        std::vector<LodCursor::Step> steps;
        std::vector<std::vector<Triangle>> levels{cursor.faces()};
        while (cursor.refine()) {
            steps.push_back(cursor.last_step());
            EXPECT_EQ(steps.back().t, pm.base.positions.size() + steps.size() - 1);
            levels.push_back(cursor.faces());
        }
        std::vector<Triangle> faces = cursor.faces();
        auto set = [&](const LodCursor::Step& step, uint32_t v) {
            for (uint32_t c : step.moved_corners) faces[c / 3][c % 3] = v;
        };
        for (size_t k = steps.size(); k-- > 0;) {
            set(steps[k], steps[k].s);
            ASSERT_EQ(std::vector<Triangle>(faces.begin(), faces.begin() + long(levels[k].size())), levels[k]) << k;
        }
        for (size_t k = 0; k < steps.size(); ++k) {
            set(steps[k], steps[k].t);
            ASSERT_EQ(std::vector<Triangle>(faces.begin(), faces.begin() + long(levels[k + 1].size())), levels[k + 1])
                << k;
        }
    }
}

TEST(LodCursor, RejectsAnInvalidBase) {
    QuantizedMesh bad = tetra();
    std::swap(bad.faces[0][1], bad.faces[0][2]);
    EXPECT_THROW(LodCursor(ProgressiveMesh{bad, {}}), Error);
}

namespace {

// The direction rule of docs/format.md, replayed independently of the engine: each collapse keeps
// the endpoint that costs less under Q_s + Q_t, and on a tie the smaller (x, y, z).
void expect_cheaper_direction_every_time(const QuantizedMesh& mesh) {
    std::map<GridPoint, Quadric> quadric;
    std::set<std::pair<uint32_t, uint32_t>> directed;
    for (const Triangle& f : mesh.faces)
        for (int i = 0; i < 3; ++i) directed.insert({f[i], f[(i + 1) % 3]});
    const auto& p = mesh.positions;
    for (const Triangle& f : mesh.faces) {  // summed in the engine's order: the sums decide ties
        const Quadric q = face_quadric(p[f[1]], p[f[2]], p[f[0]]);
        for (uint32_t v : f) quadric[p[v]] += q;
        for (int i = 0; i < 3; ++i) {
            const uint32_t u = f[i], v = f[(i + 1) % 3], w = f[(i + 2) % 3];
            if (directed.count({v, u})) continue;
            const Quadric b = border_quadric(p[u], p[v], p[w]);
            quadric[p[u]] += b, quadric[p[v]] += b;
        }
    }
    const ProgressiveMesh pm = simplify(mesh, Engine::fast);
    for (size_t k = pm.splits.size(); k-- > 0;) {
        const VSplit& split = pm.splits[k];
        const Quadric q = quadric.at(split.s) + quadric.at(split.t);
        const double cs = q.evaluate(split.s), ct = q.evaluate(split.t);
        ASSERT_TRUE(cs < ct || (cs == ct && pack(split.s) < pack(split.t)))
            << "collapse " << pm.splits.size() - 1 - k << " keeps the dearer end: " << cs << " vs " << ct;
        quadric[split.s] = q;
        quadric.erase(split.t);
    }
}

}  // namespace

TEST(FastEngine, EveryCollapseKeepsTheCheaperEnd) {
    expect_cheaper_direction_every_time(prepared(gen::icosphere(4), 128));
    expect_cheaper_direction_every_time(prepared(gen::torus(40, 24), 64));
    expect_cheaper_direction_every_time(prepared(gen::grid(30), 32));
    expect_cheaper_direction_every_time(prepared(read_mesh(std::string(PMTOK_DATA_DIR) + "/bunny.obj"), 128));
}

namespace pmtok {
namespace {

// ring_places() (a face count, + 2 at a border, by one XOR pass) against ring(), which walks the fan:
// a ring has a place per neighbour, and a border ring one more for the gap. Checked for the vertices
// each split touches, and every vertex at some levels, on meshes with and without borders.
// Returns how many border rings it saw.
size_t expect_ring_places_match(const QuantizedMesh& input) {
    const ProgressiveMesh pm = simplify(input, Engine::fast);
    ReplayMesh mesh(pm.base);
    std::vector<uint32_t> ring;
    bool boundary = false;
    size_t borders = 0;
    auto expect_at = [&](uint32_t v) {
        mesh.ring(v, ring, boundary);
        borders += boundary;
        ASSERT_EQ(mesh.ring_places(v), uint32_t(ring.size() + boundary)) << "vertex " << v << " after "
                                                                          << mesh.applied() << " splits";
    };
    for (uint32_t v = 0; v < mesh.positions().size(); ++v) expect_at(v);
    for (size_t k = 0; k < pm.splits.size(); ++k) {
        const VSplit& split = pm.splits[k];
        const uint32_t s = mesh.find(split.s), l = split.has_l ? mesh.find(split.l) : ReplayMesh::kNil,
                       r = split.has_r ? mesh.find(split.r) : ReplayMesh::kNil;
        if (mesh.apply(split) != SplitError::none) {
            ADD_FAILURE() << "split " << k << " refused";
            return borders;
        }
        for (uint32_t v : {s, l, r, uint32_t(mesh.positions().size() - 1)})
            if (v != ReplayMesh::kNil) expect_at(v);
        if (k % 97 == 0)
            for (uint32_t v = 0; v < mesh.positions().size(); ++v) expect_at(v);
    }
    return borders;
}

TEST(ReplayMesh, RingPlacesCountTheRingAndTheGapAtEveryLevel) {
    EXPECT_GT(expect_ring_places_match(prepared(gen::grid(20), 64)), 0u);
    EXPECT_GT(expect_ring_places_match(prepared(gen::open_fan(7), 64)), 0u);
    expect_ring_places_match(prepared(gen::torus(30, 20), 64));
    expect_ring_places_match(prepared(read_mesh(std::string(PMTOK_DATA_DIR) + "/bunny.obj"), 128));
}

// A list keeps its block's capacity when it shrinks: refilling it (as ReplayMesh::apply does with
// s's corners) must not move it again, and the contents survive every move.
TEST(CornerLists, ShrinkingKeepsTheCapacity) {
    CornerLists lists;
    lists.add_vertex();
    lists.add_vertex();
    for (uint32_t c = 0; c < 20; ++c) lists.push(0, c);  // 8 -> 16 -> 32
    ASSERT_EQ(lists.size(0), 20u);
    for (uint32_t c = 0; c < 20; ++c) EXPECT_EQ(lists.begin(0)[c], c);
    const uint32_t* block = lists.begin(0);
    lists.clear(0);
    for (uint32_t c = 0; c < 32; ++c) lists.push(0, 100 + c);  // fits the 32 it has
    EXPECT_EQ(lists.begin(0), block);
    lists.push(0, 132);  // the 33rd moves it
    ASSERT_EQ(lists.size(0), 33u);
    for (uint32_t c = 0; c < 33; ++c) EXPECT_EQ(lists.begin(0)[c], 100 + c);
    lists.remove(0, 105);  // the last one takes its place
    EXPECT_EQ(lists.size(0), 32u);
    EXPECT_EQ(lists.begin(0)[5], 132u);
    EXPECT_EQ(lists.size(1), 0u);
}

}  // namespace
}  // namespace pmtok
