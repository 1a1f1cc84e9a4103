#include <algorithm>

#include "pmtok/error.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/progressive.hpp"
#include "progressive/replay.hpp"

namespace pmtok {

const char* to_string(SplitError error) {
    switch (error) {
        case SplitError::none: return "none";
        case SplitError::s_not_vertex: return "s_not_vertex";
        case SplitError::l_not_neighbor: return "l_not_neighbor";
        case SplitError::r_not_neighbor: return "r_not_neighbor";
        case SplitError::l_equals_r: return "l_equals_r";
        case SplitError::both_nil: return "both_nil";
        case SplitError::nil_at_interior: return "nil_at_interior";
        case SplitError::t_occupied: return "t_occupied";
    }
    return "unknown";
}

struct LodCursor::State {
    ProgressiveMesh pm;
    ReplayMesh mesh;
};

LodCursor::LodCursor(ProgressiveMesh pm) : state_(std::make_unique<State>()) {
    std::string detail;
    if (check_oriented_manifold(pm.base, &detail) != Rejection::none)
        throw Error(ErrorKind::invalid_argument, "invalid base mesh: " + detail);
    state_->mesh = ReplayMesh(pm.base);
    state_->pm = std::move(pm);
}
LodCursor::~LodCursor() = default;
LodCursor::LodCursor(LodCursor&&) noexcept = default;
LodCursor& LodCursor::operator=(LodCursor&&) noexcept = default;

size_t LodCursor::level() const { return state_->mesh.applied(); }
size_t LodCursor::levels() const { return state_->pm.splits.size(); }

bool LodCursor::refine() {
    const size_t k = level();
    if (k >= levels()) return false;
    const VSplit& v = state_->pm.splits[k];
    const SplitError e = state_->mesh.apply(v);
    if (e != SplitError::none)
        throw Error(ErrorKind::invalid_sequence, "split " + std::to_string(k) + " is invalid: " + to_string(e));
    return true;
}

bool LodCursor::coarsen() {
    if (level() == 0) return false;
    state_->mesh.undo();
    return true;
}

void LodCursor::seek(size_t k) {
    k = std::min(k, levels());
    while (level() > k) coarsen();
    // All at once, which prefetches ahead; refine() then names a split apply() refused.
    state_->mesh.apply(state_->pm.splits.data() + level(), k - level());
    while (level() < k) refine();
}

const std::vector<GridPoint>& LodCursor::positions() const { return state_->mesh.positions(); }
const std::vector<Triangle>& LodCursor::faces() const { return state_->mesh.faces(); }
const ProgressiveMesh& LodCursor::progressive() const { return state_->pm; }
LodCursor::Step LodCursor::last_step() const {
    if (level() == 0) throw Error(ErrorKind::invalid_argument, "LodCursor::last_step: no split at level 0");
    Step step;
    step.s = state_->mesh.last_s();
    step.t = uint32_t(positions().size() - 1);
    state_->mesh.last_moved_corners(step.moved_corners);
    return step;
}

QuantizedMesh LodCursor::mesh() const { return QuantizedMesh{state_->pm.base.bins, positions(), faces()}; }

QuantizedMesh reconstruct(const ProgressiveMesh& pm, size_t level) {
    LodCursor cursor(pm);
    cursor.seek(level);
    return cursor.mesh();
}

namespace {

// Faces as position triples, each rotated to start at its smallest position, then sorted.
std::vector<std::array<GridPoint, 3>> canonical_faces(const QuantizedMesh& m) {
    std::vector<std::array<GridPoint, 3>> out;
    out.reserve(m.faces.size());
    for (const Triangle& f : m.faces) {
        std::array<GridPoint, 3> p{m.positions[f[0]], m.positions[f[1]], m.positions[f[2]]};
        const int first = int(std::min_element(p.begin(), p.end()) - p.begin());
        std::rotate(p.begin(), p.begin() + first, p.end());
        out.push_back(p);
    }
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace

bool same_mesh(const QuantizedMesh& a, const QuantizedMesh& b) {
    if (a.bins != b.bins || a.faces.size() != b.faces.size() || a.positions.size() != b.positions.size()) return false;
    return canonical_faces(a) == canonical_faces(b);
}

std::vector<size_t> level_face_counts(const ProgressiveMesh& pm) {
    std::vector<size_t> faces(pm.splits.size() + 1);
    faces[0] = pm.base.faces.size();
    for (size_t k = 0; k < pm.splits.size(); ++k) faces[k + 1] = faces[k] + pm.splits[k].faces_added();
    return faces;
}

size_t finest_level_within(const std::vector<size_t>& level_face_counts, size_t max_faces) {
    const auto it = std::upper_bound(level_face_counts.begin(), level_face_counts.end(), max_faces);
    return it == level_face_counts.begin() ? 0 : size_t(it - level_face_counts.begin()) - 1;
}

std::vector<size_t> evenly_spaced_levels(size_t splits, size_t count) {
    std::vector<size_t> levels;
    if (count == 1) levels.push_back(splits);
    for (size_t i = 0; count > 1 && i < count; ++i) {
        const size_t level = (i * splits + (count - 1) / 2) / (count - 1);
        if (levels.empty() || levels.back() != level) levels.push_back(level);  // ascending in i
    }
    return levels;
}

}  // namespace pmtok
