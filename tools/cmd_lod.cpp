// pmtok lod: levels of detail of one mesh, written as mesh files, as one GLB (--single) or as a picture
// (--strip).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "common.hpp"
#include "pmtok/error.hpp"
#include "pmtok/pictures.hpp"

namespace pmtok::cli {
namespace {

namespace fs = std::filesystem;

// "lod<NN>-<faces>f", NN the zero-padded index of level i of `count`: file and node names sort by level.
std::string level_name(size_t i, size_t count, size_t faces) {
    const size_t width = std::max<size_t>(2, std::to_string(count - 1).size());
    std::string index = std::to_string(i);
    if (index.size() < width) index.insert(0, width - index.size(), '0');
    return "lod" + index + "-" + std::to_string(faces) + "f";
}

struct LodOptions {
    std::string input;
    std::string dir;
    size_t levels = 5;
    std::vector<size_t> faces;
    std::string format = "obj";
    uint32_t bins = 128;
    std::string engine = "fast";
    bool grid = false;
    bool single = false;
    std::string strip;
    CLI::Option* faces_opt = nullptr;
    CLI::Option* format_opt = nullptr;
};

Mesh output_mesh(const QuantizedMesh& q, bool grid) { return grid ? grid_mesh(q) : dequantize(q); }

// DIR/<stem>-lod<NN>-<faces>f.<ext>, one file per chosen level.
void write_level_files(const LodOptions& o, LodCursor& cursor, const std::vector<size_t>& chosen) {
    std::error_code ec;
    fs::create_directories(o.dir, ec);
    if (ec || !fs::is_directory(o.dir))
        throw Failure(kExitInput, o.dir + ": cannot create the output directory" + (ec ? ": " + ec.message() : ""));
    const std::string stem = fs::path(o.input).stem().string();
    for (size_t i = 0; i < chosen.size(); ++i) {
        cursor.seek(chosen[i]);
        const std::string name = stem + "-" + level_name(i, chosen.size(), cursor.faces().size()) + "." + o.format;
        write_output_mesh((fs::path(o.dir) / name).string(), cursor.mesh(), o.grid);
    }
}

void write_single_glb(const LodOptions& o, LodCursor& cursor, const std::vector<size_t>& chosen) {
    std::vector<LodLevel> levels;
    for (size_t i = 0; i < chosen.size(); ++i) {
        cursor.seek(chosen[i]);
        levels.push_back({level_name(i, chosen.size(), cursor.faces().size()), output_mesh(cursor.mesh(), o.grid)});
    }
    try {
        write_lod_glb(o.dir, levels);
    } catch (const Error& e) {
        throw Failure(e.kind() == ErrorKind::invalid_argument ? kExitUsage : kExitInput, with_path(o.dir, e.what()));
    }
}

void write_strip(const LodOptions& o, LodCursor& cursor, const std::vector<size_t>& chosen) {
    std::vector<QuantizedMesh> levels;
    std::vector<std::string> captions;
    for (const size_t level : chosen) {
        cursor.seek(level);
        levels.push_back(cursor.mesh());
        captions.push_back(std::to_string(cursor.faces().size()) + " faces");
    }
    try {
        write_png(o.strip, render_strip(levels, captions));
    } catch (const Error& e) {
        throw Failure(kExitInput, with_path(o.strip, e.what()));
    }
}

int run_lod(const LodOptions& o) {
    if (o.dir.empty() && o.strip.empty())
        throw Failure(kExitUsage, "lod: give -o DIR (or -o FILE.glb with --single) or --strip FILE.png");
    if (o.single && o.dir.empty()) throw Failure(kExitUsage, "lod: --single needs -o FILE.glb");
    if (o.single && o.format_opt->count() > 0 && o.format != "glb")
        throw Failure(kExitUsage, "lod: --single writes one .glb (--format glb), not ." + o.format);
    EncodeResult r = encode_single_mesh(o.input, encode_options(o.bins, o.engine, 0));

    const ProgressiveMesh& pm = r.progressive;
    const size_t n = pm.splits.size();
    const std::vector<size_t> faces = level_face_counts(pm);

    std::vector<size_t> chosen;
    if (o.faces_opt->count() > 0) {
        for (const size_t budget : o.faces) chosen.push_back(finest_level_within(faces, budget));
    } else {
        chosen = evenly_spaced_levels(n, o.levels);
    }
    std::sort(chosen.begin(), chosen.end());
    chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());

    LodCursor cursor(std::move(r.progressive));
    if (o.single) {
        write_single_glb(o, cursor, chosen);
    } else if (!o.dir.empty()) {
        write_level_files(o, cursor, chosen);
    }
    if (!o.strip.empty()) write_strip(o, cursor, chosen);
    return kExitOk;
}

}  // namespace

Command add_lod(CLI::App& parent) {
    auto o = std::make_shared<LodOptions>();
    CLI::App* app = parent.add_subcommand(
        "lod",
        "Write levels of detail M0..M of one mesh as DIR/<stem>-lod<NN>-<faces>f.<ext>, as one .glb "
        "(--single) or as a captioned PNG strip (--strip)");
    app->add_option("mesh", o->input, "The mesh file")->required();
    app->add_option("-o,--output", o->dir, "Output directory (created when missing); with --single, the .glb file");
    CLI::Option* levels = app->add_option("--levels", o->levels, "K evenly spaced levels from M0 to M inclusive")
                              ->check(CLI::Range(size_t(1), size_t(100000)))
                              ->capture_default_str();
    o->faces_opt =
        app->add_option("--faces", o->faces, "Face budgets F1,F2,...: the finest level with at most F faces each")
            ->delimiter(',');
    levels->excludes(o->faces_opt);
    o->format_opt = app->add_option("--format", o->format, "Output mesh format")
                        ->check(CLI::IsMember({"obj", "ply", "off", "stl", "glb"}))
                        ->capture_default_str();
    app->add_flag("--single", o->single,
                  "Write every chosen level into the one .glb -o names, as nodes linked by MSFT_lod");
    app->add_option("--strip", o->strip, "Also draw the chosen levels side by side, captioned, into this .png");
    app->add_flag("--grid", o->grid, "Write integer grid coordinates instead of dequantizing to [-1, 1]");
    add_bins_option(*app, o->bins);
    add_engine_option(*app, o->engine);
    return {app, [o] { return run_lod(*o); }};
}

}  // namespace pmtok::cli
