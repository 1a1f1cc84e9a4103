// pmtok lod: levels of detail of one mesh, written as mesh files.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "common.hpp"
#include "pmtok/error.hpp"

namespace pmtok::cli {
namespace {

namespace fs = std::filesystem;

struct LodOptions {
    std::string input;
    std::string dir;
    size_t levels = 5;
    std::vector<size_t> faces;
    std::string format = "obj";
    uint32_t bins = 128;
    std::string engine = "fast";
    bool grid = false;
    CLI::Option* faces_opt = nullptr;
};

int run_lod(const LodOptions& o) {
    check_single_mesh_path(o.input);
    EncodeResult r;
    try {
        r = encode_file(o.input, encode_options(o.bins, o.engine, 0));
    } catch (const Error& e) {
        throw Failure(kExitInput, with_path(o.input, e.what()));
    }
    if (!r.accepted())
        throw Failure(kExitRejected, o.input + ": rejected: " + to_string(r.prepared.rejection) +
                                         (r.prepared.detail.empty() ? "" : " (" + r.prepared.detail + ")"));

    const ProgressiveMesh& pm = r.progressive;
    const size_t n = pm.splits.size();
    const std::vector<size_t> faces = level_face_counts(pm);

    std::vector<size_t> chosen;
    if (o.faces_opt->count() > 0) {
        for (const size_t budget : o.faces) chosen.push_back(finest_level_within(faces, budget));
    } else if (o.levels == 1) {
        chosen.push_back(n);
    } else {
        for (size_t i = 0; i < o.levels; ++i) chosen.push_back((i * n + (o.levels - 1) / 2) / (o.levels - 1));
    }
    std::sort(chosen.begin(), chosen.end());
    chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());

    std::error_code ec;
    fs::create_directories(o.dir, ec);
    if (ec || !fs::is_directory(o.dir))
        throw Failure(kExitInput, o.dir + ": cannot create the output directory" + (ec ? ": " + ec.message() : ""));

    const std::string stem = fs::path(o.input).stem().string();
    const int width = std::max<int>(2, int(std::to_string(chosen.size() - 1).size()));
    LodCursor cursor(std::move(r.progressive));
    for (size_t i = 0; i < chosen.size(); ++i) {
        cursor.seek(chosen[i]);
        std::string index = std::to_string(i);
        if (index.size() < size_t(width)) index.insert(0, size_t(width) - index.size(), '0');
        const std::string name =
            stem + "-lod" + index + "-" + std::to_string(cursor.faces().size()) + "f." + o.format;
        write_output_mesh((fs::path(o.dir) / name).string(), cursor.mesh(), o.grid);
    }
    return kExitOk;
}

}  // namespace

Command add_lod(CLI::App& parent) {
    auto o = std::make_shared<LodOptions>();
    CLI::App* app = parent.add_subcommand(
        "lod", "Write levels of detail M0..M of one mesh as DIR/<stem>-lod<NN>-<faces>f.<ext>");
    app->add_option("mesh", o->input, "The mesh file")->required();
    app->add_option("-o,--output", o->dir, "Output directory (created when missing)")->required();
    CLI::Option* levels = app->add_option("--levels", o->levels, "K evenly spaced levels from M0 to M inclusive")
                              ->check(CLI::Range(size_t(1), size_t(100000)))
                              ->capture_default_str();
    o->faces_opt = app->add_option("--faces", o->faces, "Face budgets F1,F2,...: the finest level with at most F faces each")
                       ->delimiter(',');
    levels->excludes(o->faces_opt);
    app->add_option("--format", o->format, "Output mesh format")
        ->check(CLI::IsMember({"obj", "ply", "off", "stl", "glb"}))
        ->capture_default_str();
    app->add_flag("--grid", o->grid, "Write integer grid coordinates instead of dequantizing to [-1, 1]");
    add_bins_option(*app, o->bins);
    add_engine_option(*app, o->engine);
    return {app, [o] { return run_lod(*o); }};
}

}  // namespace pmtok::cli
