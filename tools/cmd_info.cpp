// pmtok info: what reading, cleaning and validating each mesh finds.
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "common.hpp"
#include "pmtok/error.hpp"
#include "pmtok/io.hpp"

namespace pmtok::cli {
namespace {

struct InfoOptions {
    std::vector<std::string> inputs;
    uint32_t bins = 128;
    bool json = false;
    unsigned jobs = 1;
};

struct InfoResult {
    std::string path;
    std::string error;  // set when the file could not be read
    ReadReport read;
    size_t vertices_read = 0, faces_read = 0;
    Prepared prepared;
};

InfoResult inspect(const Input& in, uint32_t bins) {
    InfoResult r;
    r.path = in.path;
    if (!in.error.empty()) {
        r.error = in.error;
        return r;
    }
    try {
        check_single_mesh_path(in.path);
        const Mesh mesh = read_mesh(in.path, &r.read);
        r.vertices_read = mesh.positions.size();
        r.faces_read = mesh.faces.size();
        PrepareOptions options;
        options.bins = bins;
        r.prepared = prepare(mesh, options);
        r.prepared.mesh = {};  // not needed for the report
    } catch (const Failure& f) {
        r.error = f.what();
    } catch (const Error& e) {
        r.error = with_path(in.path, e.what());
    } catch (const std::bad_alloc&) {
        r.error = in.path + ": out of memory";
    }
    return r;
}

Json info_json(const InfoResult& r) {
    Json j;
    j["path"] = r.path;
    if (!r.error.empty()) {
        j["status"] = "error";
        j["error"] = r.error;
        return j;
    }
    const CleanReport& c = r.prepared.report;
    j["status"] = r.prepared.accepted() ? "accepted" : "rejected";
    j["format"] = to_string(r.read.format);
    j["read"] = {{"vertices", r.vertices_read},
                 {"faces", r.faces_read},
                 {"polygons_triangulated", r.read.polygons_triangulated},
                 {"skipped_primitives", r.read.skipped_primitives},
                 {"skipped_elements", r.read.skipped_elements}};
    j["cleaned"] = {{"vertices", c.vertices_out}, {"faces", c.faces_out}};
    j["clean_report"] = to_json(c);
    // The topology is only computed in full for an accepted mesh.
    if (r.prepared.accepted()) {
        j["components"] = c.components;
        j["boundary_loops"] = c.boundary_loops;
        j["euler_characteristic"] = c.euler_characteristic;
    } else {
        j["components"] = j["boundary_loops"] = j["euler_characteristic"] = nullptr;
    }
    j["accepted"] = r.prepared.accepted();
    if (r.prepared.accepted()) {
        j["rejection"] = nullptr;
        j["detail"] = nullptr;
    } else {
        j["rejection"] = to_string(r.prepared.rejection);
        j["detail"] = r.prepared.detail;
    }
    return j;
}

std::string info_text(const InfoResult& r) {
    std::ostringstream out;
    const CleanReport& c = r.prepared.report;
    out << r.path << ": ";
    if (r.prepared.accepted()) out << "accepted\n";
    else out << "rejected: " << to_string(r.prepared.rejection) << (r.prepared.detail.empty() ? "" : " (" + r.prepared.detail + ")") << '\n';
    auto row = [&](const char* key, const std::string& value) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "  %-23s ", key);
        out << buf << value << '\n';
    };
    auto vf = [](size_t v, size_t f) { return std::to_string(v) + " vertices, " + std::to_string(f) + " faces"; };
    row("format", to_string(r.read.format));
    row("read", vf(r.vertices_read, r.faces_read));
    if (r.read.polygons_triangulated) row("polygons triangulated", std::to_string(r.read.polygons_triangulated));
    if (r.read.skipped_primitives) row("skipped primitives", std::to_string(r.read.skipped_primitives));
    if (r.read.skipped_elements) row("skipped elements", std::to_string(r.read.skipped_elements));
    row("cleaned", vf(c.vertices_out, c.faces_out));
    row("merged vertices", std::to_string(c.vertices_merged));
    row("degenerate faces", std::to_string(c.degenerate_faces));
    row("duplicate faces", std::to_string(c.duplicate_faces));
    row("opposite faces", std::to_string(c.opposite_faces));
    row("unreferenced vertices", std::to_string(c.unreferenced_vertices));
    row("flipped faces", std::to_string(c.faces_flipped));
    if (c.faces_removed_by_repair) row("faces removed by repair", std::to_string(c.faces_removed_by_repair));
    if (r.prepared.accepted()) {  // the topology is only computed in full for an accepted mesh
        row("components", std::to_string(c.components));
        row("boundary edges", std::to_string(c.boundary_edges));
        row("boundary loops", std::to_string(c.boundary_loops));
        row("euler characteristic", std::to_string(c.euler_characteristic));
    }
    return out.str();
}

int run_info(const InfoOptions& o) {
    const std::vector<Input> inputs = expand_inputs(o.inputs);
    Progress progress(inputs.size());
    bool any_error = false;
    size_t printed = 0;
    Json meshes = Json::array();
    parallel_map<InfoResult>(
        inputs.size(), o.jobs,
        [&](size_t i) {
            InfoResult r = inspect(inputs[i], o.bins);
            progress.tick(r.error.empty() && !r.prepared.accepted());
            return r;
        },
        [&](size_t, const InfoResult& r) {
            if (!r.error.empty()) {
                any_error = true;
                progress.clear();
                print_error(r.error);
            }
            if (o.json) {
                meshes.push_back(info_json(r));
            } else if (r.error.empty()) {
                progress.clear();
                std::cout << (printed++ ? "\n" : "") << info_text(r);
                std::cout.flush();
            }
        });
    progress.finish();
    if (o.json) {
        Json j;
        j["bins"] = o.bins;
        j["meshes"] = std::move(meshes);
        print_json(j);
    }
    return any_error ? kExitInput : kExitOk;
}

}  // namespace

Command add_info(CLI::App& parent) {
    auto o = std::make_shared<InfoOptions>();
    CLI::App* app = parent.add_subcommand(
        "info", "What reading, cleaning and validating each mesh finds; accepted or why not");
    app->add_option("meshes", o->inputs, "Mesh files, directories (searched recursively) or @list files")
        ->required();
    add_bins_option(*app, o->bins);
    app->add_flag("--json", o->json, "Print one JSON object {\"bins\", \"meshes\": [...]}");
    add_jobs_option(*app, o->jobs);
    return {app, [o] { return run_info(*o); }};
}

}  // namespace pmtok::cli
