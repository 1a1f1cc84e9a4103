#include "peers.hpp"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/GarlandHeckbert_plane_policies.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>
#include <meshoptimizer.h>

#include <cfloat>
#include <stdexcept>

namespace bench {

// ---- CGAL ---------------------------------------------------------------------------------------

namespace {

namespace SMS = CGAL::Surface_mesh_simplification;
using K = CGAL::Simple_cartesian<double>;
using CgalMesh = CGAL::Surface_mesh<K::Point_3>;
using GhPolicies = SMS::GarlandHeckbert_plane_policies<CgalMesh, K>;

// Placement at whichever endpoint the GH cost (merged quadric of v0 and v1) rates cheaper.
struct LowerCostEndpoint {
    const GhPolicies* gh;
    template <typename Profile>
    boost::optional<typename Profile::Point> operator()(const Profile& profile) const {
        using OP = boost::optional<typename Profile::Point>;
        const auto& cost = gh->get_cost();
        const auto at_p0 = cost(profile, OP(profile.p0()));
        const auto at_p1 = cost(profile, OP(profile.p1()));
        if (at_p0 && at_p1 && *at_p1 < *at_p0) return OP(profile.p1());
        return OP(profile.p0());
    }
};

struct Exhaust {
    template <typename FT, typename Profile>
    bool operator()(const FT&, const Profile&, std::size_t, std::size_t) const {
        return false;
    }
};

}  // namespace

template <>
struct CgalEdgeCollapse::Impl {
    CgalMesh pristine, work;
};

template <>
CgalEdgeCollapse::PeerCollapse(const pmtok::QuantizedMesh& mesh) : impl_(std::make_unique<Impl>()) {
    CgalMesh& sm = impl_->pristine;
    sm.reserve(CgalMesh::size_type(mesh.positions.size()), CgalMesh::size_type(mesh.faces.size() * 3 / 2 + 3),
               CgalMesh::size_type(mesh.faces.size()));
    for (const pmtok::GridPoint& p : mesh.positions) sm.add_vertex(K::Point_3(p[0], p[1], p[2]));
    for (const pmtok::Triangle& f : mesh.faces)
        if (sm.add_face(CgalMesh::Vertex_index(f[0]), CgalMesh::Vertex_index(f[1]), CgalMesh::Vertex_index(f[2])) ==
            CgalMesh::null_face())
            throw std::runtime_error("CGAL Surface_mesh refused a face");
}
template <>
void CgalEdgeCollapse::reset() {
    impl_->work = impl_->pristine;
}

template <>
size_t CgalEdgeCollapse::run() {
    CgalMesh& sm = impl_->work;
    GhPolicies gh(sm);  // attaches its quadric property to the working copy; filled by edge_collapse
    const LowerCostEndpoint placement{&gh};
    return size_t(
        SMS::edge_collapse(sm, Exhaust{}, CGAL::parameters::get_cost(gh.get_cost()).get_placement(placement)));
}

template <>
size_t CgalEdgeCollapse::faces() const {
    return impl_->work.number_of_faces();
}

// ---- OpenMesh -----------------------------------------------------------------------------------

namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
    typedef OpenMesh::Vec3d Point;
    typedef OpenMesh::Vec3d Normal;
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

}  // namespace

template <>
struct OpenMeshDecimater::Impl {
    OmMesh pristine, work;
};

template <>
OpenMeshDecimater::PeerCollapse(const pmtok::QuantizedMesh& mesh) : impl_(std::make_unique<Impl>()) {
    OmMesh& m = impl_->pristine;
    m.reserve(mesh.positions.size(), mesh.faces.size() * 3 / 2 + 3, mesh.faces.size());
    std::vector<OmMesh::VertexHandle> vh;
    vh.reserve(mesh.positions.size());
    for (const pmtok::GridPoint& p : mesh.positions) vh.push_back(m.add_vertex(OmMesh::Point(p[0], p[1], p[2])));
    for (const pmtok::Triangle& f : mesh.faces)
        if (!m.add_face(vh[f[0]], vh[f[1]], vh[f[2]]).is_valid()) throw std::runtime_error("OpenMesh refused a face");
}
template <>
void OpenMeshDecimater::reset() {
    impl_->work = impl_->pristine;
    // Held here so the deleted flags outlive the decimater (which releases what it requested) and
    // faces() can count the result; one byte per face, negligible next to the decimation.
    impl_->work.request_face_status();
}

template <>
size_t OpenMeshDecimater::run() {
    OmMesh& m = impl_->work;
    // Face normals for ModNormalFlippingT (it would compute them itself, noisily), the status
    // attributes the decimater requests and initialize() (the quadrics) are all measured work.
    m.request_face_normals();
    m.update_face_normals();
    OpenMesh::Decimater::DecimaterT<OmMesh> decimater(m);
    OpenMesh::Decimater::ModQuadricT<OmMesh>::Handle quadric;
    OpenMesh::Decimater::ModNormalFlippingT<OmMesh>::Handle flipping;
    decimater.add(quadric);
    decimater.add(flipping);
    decimater.module(quadric).unset_max_err();
    if (!decimater.initialize()) throw std::runtime_error("OpenMesh decimater did not initialize");
    const size_t collapses = decimater.decimate_to(0);
    m.release_face_normals();
    return collapses;
}

template <>
size_t OpenMeshDecimater::faces() const {
    size_t n = 0;
    for (auto f : impl_->work.faces()) n += !impl_->work.status(f).deleted();
    return n;
}

// ---- shared by both ---------------------------------------------------------------------------

template <typename Library>
PeerCollapse<Library>::~PeerCollapse() = default;
template <typename Library>
PeerCollapse<Library>::PeerCollapse(PeerCollapse&&) noexcept = default;

template class PeerCollapse<CgalLibrary>;
template class PeerCollapse<OpenMeshLibrary>;

// ---- meshoptimizer ------------------------------------------------------------------------------

MeshoptSimplify::MeshoptSimplify(const pmtok::QuantizedMesh& mesh) {
    positions_.reserve(mesh.positions.size() * 3);
    for (const pmtok::GridPoint& p : mesh.positions)
        for (uint16_t c : p) positions_.push_back(float(c));
    indices_.reserve(mesh.faces.size() * 3);
    for (const pmtok::Triangle& f : mesh.faces)
        for (uint32_t v : f) indices_.push_back(v);
    destination_.resize(indices_.size());
}

size_t MeshoptSimplify::run() {
    const size_t n = meshopt_simplify(destination_.data(), indices_.data(), indices_.size(), positions_.data(),
                                      positions_.size() / 3, 3 * sizeof(float), 0, FLT_MAX, 0, nullptr);
    return n / 3;
}

}  // namespace bench
