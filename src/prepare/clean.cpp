#include <algorithm>
#include <cmath>
#include <cstring>

#include "pmtok/error.hpp"
#include "pmtok/prepare.hpp"
#include "prepare/reference_soup.hpp"
#include "prepare/topology.hpp"
#include "util/flat_map.hpp"

namespace pmtok {

const char* to_string(Rejection reason) {
    switch (reason) {
        case Rejection::none: return "none";
        case Rejection::unreadable: return "unreadable";
        case Rejection::empty: return "empty";
        case Rejection::non_finite: return "non_finite";
        case Rejection::degenerate_bounds: return "degenerate_bounds";
        case Rejection::non_manifold_edge: return "non_manifold_edge";
        case Rejection::non_manifold_vertex: return "non_manifold_vertex";
        case Rejection::non_orientable: return "non_orientable";
    }
    return "unknown";
}

const char* to_string(RepairMethod method) {
    switch (method) {
        case RepairMethod::cut: return "cut";
        case RepairMethod::remove: return "remove";
    }
    return "unknown";
}

bool parse_repair_method(const std::string& name, RepairMethod& method) {
    for (RepairMethod m : {RepairMethod::cut, RepairMethod::remove})
        if (name == to_string(m)) {
            method = m;
            return true;
        }
    return false;
}

namespace {

Prepared reject(Prepared&& p, Rejection why, std::string detail) {
    p.rejection = why;
    p.detail = std::move(detail);
    p.mesh.positions.clear();
    p.mesh.faces.clear();
    return std::move(p);
}

// A face key independent of the starting corner: rotate so the smallest index comes first.
Triangle rotate_min_first(const Triangle& t) {
    if (t[1] < t[0] && t[1] < t[2]) return {t[1], t[2], t[0]};
    if (t[2] < t[0] && t[2] < t[1]) return {t[2], t[0], t[1]};
    return t;
}

void check_indices(const std::vector<Triangle>& faces, size_t vertex_count) {
    for (size_t f = 0; f < faces.size(); ++f)
        for (uint32_t v : faces[f])
            if (v >= vertex_count)
                throw Error(ErrorKind::invalid_argument, "face " + std::to_string(f) + " uses vertex " +
                                                             std::to_string(v) + " of " + std::to_string(vertex_count));
}

void check_bins(uint32_t bins) {
    if (bins < kMinBins || bins > kMaxBins)
        throw Error(ErrorKind::invalid_argument, "bins must be in [" + std::to_string(kMinBins) + ", " +
                                                     std::to_string(kMaxBins) + "], got " + std::to_string(bins));
}

// A grid mesh's positions must lie on its grid: every coordinate below bins.
void check_on_grid(const QuantizedMesh& m) {
    check_bins(m.bins);
    for (size_t v = 0; v < m.positions.size(); ++v)
        for (uint16_t c : m.positions[v])
            if (c >= m.bins)
                throw Error(ErrorKind::invalid_argument, "vertex " + std::to_string(v) + " has coordinate " +
                                                             std::to_string(c) + ", outside the grid of " +
                                                             std::to_string(m.bins) + " bins");
}

// Compacts vertices to those `faces` use, then validates and orients. On success the mesh and the
// report's topology fields are set; otherwise out.detail says why. `out.mesh.positions` holds the
// merged positions on entry (and, after a cut, `copies` used copies of them).
Rejection finish(Prepared& out, std::vector<Triangle> faces, size_t copies = 0) {
    CleanReport& r = out.report;
    std::vector<GridPoint>& positions = out.mesh.positions;
    std::vector<uint32_t> compact(positions.size(), topology::kNone);
    std::vector<GridPoint> used;
    used.reserve(positions.size());
    for (Triangle& f : faces)
        for (uint32_t& v : f) {
            if (compact[v] == topology::kNone) {
                compact[v] = uint32_t(used.size());
                used.push_back(positions[v]);
            }
            v = compact[v];
        }
    r.unreferenced_vertices = r.vertices_in - r.vertices_merged - (used.size() - copies);
    r.vertices_out = used.size();
    r.faces_out = faces.size();
    if (faces.empty()) {
        out.detail = "no face is left after cleaning";
        return Rejection::empty;
    }
    topology::Adjacency adj;
    Rejection why = topology::build_adjacency(faces, adj, &used, &out.detail);
    if (why == Rejection::none) why = topology::check_vertex_fans(faces, used.size(), adj, &used, &out.detail);
    if (why == Rejection::none) why = topology::orient(faces, adj, &r.faces_flipped, &r.components, &used, &out.detail);
    if (why != Rejection::none) return why;
    r.boundary_edges = adj.boundary_edges;
    r.boundary_loops = topology::count_boundary_loops(faces, adj);
    r.euler_characteristic = long(used.size()) - long(adj.edges) + long(faces.size());
    positions.swap(used);
    out.mesh.faces = std::move(faces);
    return Rejection::none;
}

// Per input vertex, the lowest-numbered input vertex at exactly the same position (`exact`), or
// itself without positions: two corners with different identities were only merged by quantization.
std::vector<uint32_t> input_identity(size_t n, const std::vector<Vec3>* exact) {
    std::vector<uint32_t> id(n);
    for (uint32_t i = 0; i < n; ++i) id[i] = i;
    if (!exact) return id;
    // Bit patterns give a total order even with NaN in an unreferenced vertex; -0 counts as 0.
    auto key = [&](uint32_t i) {
        std::array<uint64_t, 3> k;
        for (int a = 0; a < 3; ++a) {
            const double x = (*exact)[i][a] == 0 ? 0.0 : (*exact)[i][a];
            std::memcpy(&k[a], &x, sizeof x);
        }
        return k;
    };
    std::vector<std::pair<std::array<uint64_t, 3>, uint32_t>> order(n);
    for (uint32_t i = 0; i < n; ++i) order[i] = {key(i), i};
    std::sort(order.begin(), order.end());
    for (size_t i = 0, j; i < n; i = j)
        for (j = i; j < n && order[j].first == order[i].first; ++j) id[order[j].second] = order[i].second;
    return id;
}

// The cut repair of `faces` (over out.mesh.positions); see RepairMethod::cut. On success sets the mesh
// and the report and returns true; otherwise leaves out.mesh.positions as they were and says why in
// `why_not`.
bool repair_by_cutting(Prepared& out, std::vector<Triangle> faces, std::vector<uint32_t> source,
                       const PrepareOptions& options, std::string& why_not) {
    CleanReport& r = out.report;
    const size_t before = faces.size(), merged = out.mesh.positions.size();
    size_t dropped = 0;  // faces of copies that could not be separated
    for (int attempt = 0;; ++attempt) {
        std::vector<Triangle> cut_faces = faces;
        const topology::CutResult cut = topology::cut(cut_faces, merged, source, out.mesh.positions);
        // Whatever cutting leaves invalid (it should not), the removal rule fixes; it removes nothing
        // from a valid mesh.
        const size_t removed = topology::repair(cut_faces, merged + cut.copy_of.size());
        if (dropped + removed > options.repair_max * double(before)) {
            why_not = "cutting leaves " + std::to_string(dropped + removed) + " faces to remove";
            return false;
        }
        std::vector<GridPoint> positions = out.mesh.positions;
        for (uint32_t v : cut.copy_of) positions.push_back(positions[v]);
        const topology::NudgeResult moved =
            topology::nudge(positions, cut_faces, cut.copy_of, out.mesh.bins, kMaxNudge);
        if (!moved.ok) {
            // Drop the faces of the copies that cannot move and cut again. Face f of the cut mesh is
            // face f of `faces` as long as the removal rule removed nothing.
            if (removed > 0 || attempt == kMaxCutAttempts) {
                why_not = moved.detail;
                return false;
            }
            std::vector<uint8_t> drop(faces.size(), 0);
            for (uint32_t f = 0; f < cut_faces.size(); ++f)
                for (uint32_t v : cut_faces[f])
                    if (std::binary_search(moved.stuck.begin(), moved.stuck.end(), v)) drop[f] = 1;
            size_t kept = 0;
            for (size_t f = 0; f < faces.size(); ++f) {
                if (drop[f]) {
                    ++dropped;
                    continue;
                }
                for (int c = 0; c < 3; ++c) source[3 * kept + c] = source[3 * f + c];
                faces[kept++] = faces[f];
            }
            faces.resize(kept);
            source.resize(3 * kept);
            continue;
        }
        positions.swap(out.mesh.positions);
        if (finish(out, std::move(cut_faces), moved.moved) != Rejection::none) {
            positions.swap(out.mesh.positions);
            why_not = out.detail;
            return false;
        }
        r.faces_removed_by_repair = dropped + removed;
        r.vertices_cut = cut.copy_of.size();
        r.copies_moved = moved.moved;
        r.copies_moved_far = moved.far;
        r.max_displacement = moved.max_displacement;
        return true;
    }
}

// clean() on input whose bins, grid and indices are known good (prepare() has checked or made them).
// `exact` (optional) holds the positions before quantization, for the cut repair's provenance.
Prepared clean_checked(const QuantizedMesh& in, const PrepareOptions& options, const std::vector<Vec3>* exact) {
    Prepared out;
    CleanReport& r = out.report;
    r.vertices_in = in.positions.size();
    r.faces_in = in.faces.size();
    out.mesh.bins = in.bins;
    if (in.faces.empty()) return reject(std::move(out), Rejection::empty, "the mesh has no faces");

    // 1. One vertex per distinct quantized position among the referenced vertices, numbered in
    //    order of first use so the result does not depend on unreferenced vertices.
    std::vector<uint32_t> remap(in.positions.size(), topology::kNone);
    FlatMap64<uint32_t> by_position(in.faces.size());
    std::vector<GridPoint>& positions = out.mesh.positions;
    size_t referenced = 0;
    std::vector<Triangle> faces;
    faces.reserve(in.faces.size());
    // The input face behind each face, for the cut repair only (it looks back at the input vertices).
    const bool track = options.repair && options.repair_method == RepairMethod::cut;
    std::vector<uint32_t> origin;
    for (const Triangle& f : in.faces) {
        Triangle g;
        for (int c = 0; c < 3; ++c) {
            uint32_t& m = remap[f[c]];
            if (m == topology::kNone) {
                ++referenced;
                auto [slot, fresh] = by_position.insert(pack(in.positions[f[c]]), uint32_t(positions.size()));
                if (fresh) positions.push_back(in.positions[f[c]]);
                m = *slot;
            }
            g[c] = m;
        }
        // 2. Faces whose corners merged are gone.
        if (g[0] == g[1] || g[1] == g[2] || g[2] == g[0]) {
            ++r.degenerate_faces;
            continue;
        }
        faces.push_back(g);
        if (track) origin.push_back(uint32_t(&f - in.faces.data()));
    }
    r.vertices_merged = referenced - positions.size();

    // 3. Repeated faces: the first occurrence wins. A reversed repeat (same three vertices, opposite
    //    orientation) would make a two-sided sheet whose edges then carry more than two faces; the
    //    later one is dropped and counted as opposite.
    {
        // Sorting by the vertex set groups repeats; the lowest face index of each group is kept.
        std::vector<std::pair<Triangle, uint32_t>> keyed(faces.size());
        for (uint32_t f = 0; f < faces.size(); ++f) {
            Triangle k = faces[f];
            std::sort(k.begin(), k.end());
            keyed[f] = {k, f};
        }
        std::sort(keyed.begin(), keyed.end());
        std::vector<uint8_t> drop(faces.size(), 0);
        for (size_t i = 0, j; i < keyed.size(); i = j) {
            const Triangle first = rotate_min_first(faces[keyed[i].second]);
            for (j = i + 1; j < keyed.size() && keyed[j].first == keyed[i].first; ++j) {
                drop[keyed[j].second] = 1;
                (rotate_min_first(faces[keyed[j].second]) == first ? r.duplicate_faces : r.opposite_faces)++;
            }
        }
        size_t kept = 0;
        for (uint32_t f = 0; f < faces.size(); ++f)
            if (!drop[f]) {
                if (track) origin[kept] = origin[f];
                faces[kept++] = faces[f];
            }
        faces.resize(kept);
        if (track) origin.resize(kept);
    }

    // 4-5. Drop unused vertices, validate; with repair, cut or remove faces and validate again.
    std::string detail, cut_failed;
    Rejection why = finish(out, faces);
    if (why != Rejection::none && track) {
        const std::vector<uint32_t> identity = input_identity(in.positions.size(), exact);
        std::vector<uint32_t> source(faces.size() * 3);
        for (size_t h = 0; h < source.size(); ++h) source[h] = identity[in.faces[origin[h / 3]][h % 3]];
        detail = out.detail;
        std::string why_not;
        if (repair_by_cutting(out, faces, source, options, why_not)) return out;
        out.detail = detail;
        cut_failed = "cut: " + why_not + "; ";
    }
    // The removal method, or the cut's fallback.
    if (why != Rejection::none && options.repair) {
        detail = out.detail;
        const size_t before = faces.size();
        const size_t removed = topology::repair(faces, positions.size());
        if (removed <= options.repair_max * double(before)) {
            r.faces_removed_by_repair = removed;
            why = finish(out, faces);
        } else {
            out.detail = detail + " (" + cut_failed + "repair would remove " + std::to_string(removed) + " of " +
                         std::to_string(before) + " faces)";
        }
    }
    if (why != Rejection::none) return reject(std::move(out), why, out.detail);
    return out;
}

}  // namespace

Prepared clean(const QuantizedMesh& in, const PrepareOptions& options) {
    check_on_grid(in);
    check_indices(in.faces, in.positions.size());
    return clean_checked(in, options, nullptr);
}

Prepared prepare(const Mesh& mesh, const PrepareOptions& options) {
    check_bins(options.bins);
    check_indices(mesh.faces, mesh.positions.size());
    if (options.preparation == Preparation::reference) return prepare_reference(mesh, options);
    Prepared early;
    early.report.vertices_in = mesh.positions.size();
    early.report.faces_in = mesh.faces.size();
    early.mesh.bins = options.bins;
    if (mesh.faces.empty()) return reject(std::move(early), Rejection::empty, "the mesh has no faces");

    // Bounds of the referenced vertices only: stray vertices in a file must not move the grid.
    std::vector<uint8_t> used(mesh.positions.size(), 0);
    for (const Triangle& f : mesh.faces)
        for (uint32_t v : f) used[v] = 1;
    Bounds b;
    bool first = true;
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        if (!used[i]) continue;
        const Vec3& p = mesh.positions[i];
        for (int a = 0; a < 3; ++a) {
            if (!std::isfinite(p[a]))
                return reject(std::move(early), Rejection::non_finite,
                              "vertex " + std::to_string(i) + " has a non-finite coordinate");
            b.min[a] = first ? p[a] : std::min(b.min[a], p[a]);
            b.max[a] = first ? p[a] : std::max(b.max[a], p[a]);
        }
        first = false;
    }
    double extent = 0;
    for (int a = 0; a < 3; ++a) extent = std::max(extent, b.max[a] - b.min[a]);
    if (!(extent > 0) || !std::isfinite(extent))
        return reject(std::move(early), Rejection::degenerate_bounds,
                      extent > 0 ? "the bounding box extent overflows" : "all vertices are at one point");

    Mesh normalized = mesh;
    normalize(normalized, b);
    augment(normalized, options.augmentation);
    // quantize() puts every coordinate on the grid, and the indices were checked above.
    return clean_checked(quantize(normalized, options.bins), options, &mesh.positions);
}

Rejection check_oriented_manifold(const QuantizedMesh& mesh, std::string* detail) {
    const size_t n = mesh.positions.size();
    if (mesh.faces.empty()) {
        if (detail) *detail = "the mesh has no faces";
        return Rejection::empty;
    }
    FlatMap64<uint32_t> by_position(n);
    for (uint32_t i = 0; i < n; ++i)
        if (!by_position.insert(pack(mesh.positions[i]), i).second) {
            if (detail) *detail = "position " + topology::describe(mesh.positions[i]) + " is used twice";
            return Rejection::non_manifold_vertex;
        }
    check_indices(mesh.faces, n);
    for (const Triangle& f : mesh.faces)
        if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) {
            if (detail) *detail = "a face repeats a vertex";
            return Rejection::non_manifold_edge;
        }
    topology::Adjacency adj;
    Rejection why = topology::build_adjacency(mesh.faces, adj, &mesh.positions, detail);
    if (why == Rejection::none) why = topology::check_vertex_fans(mesh.faces, n, adj, &mesh.positions, detail);
    if (why == Rejection::none && !topology::is_consistently_oriented(mesh.faces, adj)) {
        if (detail) *detail = "two faces traverse a shared edge in the same direction";
        why = Rejection::non_orientable;
    }
    return why;
}

std::vector<Field> fields(const CleanReport& r) {
    auto count = [](const char* name, double n) { return Field{name, n, true}; };
    return {count("vertices_in", double(r.vertices_in)),
            count("faces_in", double(r.faces_in)),
            count("vertices_merged", double(r.vertices_merged)),
            count("degenerate_faces", double(r.degenerate_faces)),
            count("duplicate_faces", double(r.duplicate_faces)),
            count("opposite_faces", double(r.opposite_faces)),
            count("unreferenced_vertices", double(r.unreferenced_vertices)),
            count("faces_flipped", double(r.faces_flipped)),
            count("faces_removed_by_repair", double(r.faces_removed_by_repair)),
            count("vertices_cut", double(r.vertices_cut)),
            count("copies_moved", double(r.copies_moved)),
            count("copies_moved_far", double(r.copies_moved_far)),
            count("max_displacement", double(r.max_displacement)),
            count("vertices_out", double(r.vertices_out)),
            count("faces_out", double(r.faces_out)),
            count("components", double(r.components)),
            count("boundary_edges", double(r.boundary_edges)),
            count("boundary_loops", double(r.boundary_loops)),
            count("euler_characteristic", double(r.euler_characteristic))};
}

}  // namespace pmtok
