// An independent oracle for the split rule: OpenMesh's TriConnectivity::vertex_split (the inverse of
// its halfedge collapse) replays the same records; face sets must agree with LodCursor at every level.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <gtest/gtest.h>

#include <map>

#include "generators.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/progressive.hpp"

using namespace pmtok;

namespace {

using OMesh = OpenMesh::TriMesh_ArrayKernelT<>;

QuantizedMesh to_quantized(const OMesh& m, uint32_t bins) {
    QuantizedMesh out;
    out.bins = bins;
    for (auto v : m.vertices()) {
        const auto& p = m.point(v);
        out.positions.push_back({uint16_t(p[0]), uint16_t(p[1]), uint16_t(p[2])});
    }
    for (auto f : m.faces()) {
        Triangle t;
        int i = 0;
        for (auto v : m.fv_range(f)) t[i++] = uint32_t(v.idx());
        out.faces.push_back(t);
    }
    return out;
}

void expect_openmesh_agrees(const QuantizedMesh& input, Engine engine) {
    const ProgressiveMesh pm = simplify(input, engine);
    OMesh om;
    std::map<GridPoint, OMesh::VertexHandle> handle;
    auto add = [&](const GridPoint& p) { return handle[p] = om.add_vertex(OMesh::Point(p[0], p[1], p[2])); };
    for (const GridPoint& p : pm.base.positions) add(p);
    for (const Triangle& f : pm.base.faces)
        ASSERT_TRUE(om.add_face(handle[pm.base.positions[f[0]]], handle[pm.base.positions[f[1]]],
                                handle[pm.base.positions[f[2]]])
                        .is_valid());
    LodCursor cursor(pm);
    for (size_t k = 0; k < pm.splits.size(); ++k) {
        const VSplit& v = pm.splits[k];
        const OMesh::VertexHandle t = add(v.t);
        // OpenMesh: collapse(v0 -> v1) removes v0; vl is across v0 -> v1, i.e. our (t, s, l).
        om.vertex_split(t, handle[v.s], v.has_l ? handle[v.l] : OMesh::VertexHandle(),
                        v.has_r ? handle[v.r] : OMesh::VertexHandle());
        ASSERT_TRUE(cursor.refine());
        ASSERT_TRUE(same_mesh(to_quantized(om, input.bins), cursor.mesh())) << "level " << k + 1;
    }
    EXPECT_TRUE(same_mesh(to_quantized(om, input.bins), input));
}

}  // namespace

TEST(OpenMeshOracle, AgreesWithLodCursorAtEveryLevel) {
    for (Engine e : {Engine::fast, Engine::cgal})
        for (const Mesh& m : {gen::icosphere(2), gen::torus(10, 6), gen::grid(6), gen::open_fan(7),
                              gen::combine(gen::octahedron(), gen::grid(3), {3, 0, 0})}) {
            const Prepared p = prepare(m);
            ASSERT_TRUE(p.accepted());
            SCOPED_TRACE(m.faces.size());
            expect_openmesh_agrees(p.mesh, e);
        }
}
