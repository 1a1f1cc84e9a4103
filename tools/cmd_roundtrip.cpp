// pmtok roundtrip: encode every mesh, decode the tokens, and check the result is the input exactly.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include "common.hpp"
#include "util/atomic_file.hpp"
#include "pmtok/error.hpp"

namespace pmtok::cli {
namespace {

namespace fs = std::filesystem;

struct RoundtripOptions {
    RepairOptions repair;
    std::vector<std::string> inputs;
    unsigned jobs = 1;
    std::string report;
    bool json = false;
    std::string engine = "fast";
    uint32_t bins = 128;
    size_t max_tokens = 0;
};

Json report_line(const MeshOutcome& m) {
    Json j;
    j["path"] = m.path;
    j["status"] = to_string(m.status);
    if (m.reason.empty()) j["reason"] = nullptr;
    else j["reason"] = m.reason;
    const bool encoded = m.status == MeshOutcome::Status::exact || m.status == MeshOutcome::Status::mismatch;
    j["faces"] = encoded ? m.stats.faces : m.faces_in;
    j["base_faces"] = m.stats.base_faces;
    j["vsplits"] = m.stats.vsplits;
    j["tokens"] = m.stats.tokens;
    j["seconds"] = rounded(m.seconds);
    if (!m.detail.empty()) j["detail"] = m.detail;
    if (m.stats.dropped_vsplits) j["dropped_vsplits"] = m.stats.dropped_vsplits;
    return j;
}

int run_roundtrip(const RoundtripOptions& o) {
    const EncodeOptions eo = with_repair(encode_options(o.bins, o.engine, o.max_tokens), o.repair);
    const std::vector<Input> inputs = expand_inputs(o.inputs);

    // The report is written line by line under a temporary name and renamed when complete.
    std::ofstream report;
    std::string report_temp;
    if (!o.report.empty()) {
        report_temp = temporary_path_for(o.report);
        report.open(report_temp, std::ios::trunc);
        if (!report) throw Failure(kExitInput, o.report + ": cannot open the report file for writing");
    }
    struct RemoveTemp {
        const std::string& path;
        ~RemoveTemp() {
            std::error_code ec;
            if (!path.empty()) fs::remove(path, ec);
        }
    } remove_temp{report_temp};

    size_t exact = 0, mismatch = 0, errors = 0, tokens = 0, faces = 0, rejected_total = 0;
    std::map<std::string, size_t> rejected;
    double seconds = 0;
    Progress progress(inputs.size());
    encode_inputs(inputs, o.jobs, eo, true, progress, [&](const MeshOutcome& m) {
        seconds += m.seconds;
        switch (m.status) {
            case MeshOutcome::Status::exact:
                ++exact;
                tokens += m.stats.tokens;
                faces += m.stats.faces;
                break;
            case MeshOutcome::Status::rejected:
                ++rejected_total;
                ++rejected[m.reason];
                break;
            case MeshOutcome::Status::mismatch:
                ++mismatch;
                progress.clear();
                print_error(m.path + ": mismatch: " + m.reason);
                break;
            default:
                ++errors;
                progress.clear();
                print_error(m.reason);
                break;
        }
        if (report.is_open()) {
            report << report_line(m).dump(-1, ' ', false, Json::error_handler_t::replace) << '\n';
            report.flush();
        }
    });
    progress.finish();
    if (report.is_open()) {
        report.close();
        if (!report) throw Failure(kExitInput, o.report + ": write failed");
        std::error_code ec;
        fs::rename(report_temp, o.report, ec);
        if (ec) throw Failure(kExitInput, o.report + ": cannot rename the report into place: " + ec.message());
    }

    const double compression = faces ? double(tokens) / (9.0 * double(faces)) : 0;
    if (o.json) {
        Json j;
        j["meshes"] = inputs.size();
        j["exact"] = exact;
        j["rejected"] = Json(rejected);  // an object even when empty
        j["rejected_total"] = rejected_total;
        j["mismatch"] = mismatch;
        j["error"] = errors;
        j["tokens"] = tokens;
        j["faces"] = faces;
        j["compression"] = rounded(compression);
        j["seconds"] = rounded(seconds, 3);
        print_json(j);
    } else {
        std::printf("meshes      %8zu\n", inputs.size());
        std::printf("exact       %8zu\n", exact);
        std::printf("rejected    %8zu\n", rejected_total);
        for (const auto& [reason, n] : rejected) std::printf("  %-22s %zu\n", reason.c_str(), n);
        std::printf("mismatch    %8zu\n", mismatch);
        std::printf("error       %8zu\n", errors);
        std::printf("tokens      %8zu  (exact meshes)\n", tokens);
        std::printf("faces       %8zu  (exact meshes)\n", faces);
        std::printf("compression %8.4f  (tokens / (9 * faces))\n", compression);
        std::fflush(stdout);
    }
    if (mismatch) return kExitMismatch;
    if (errors) return kExitInput;
    return kExitOk;
}

}  // namespace

Command add_roundtrip(CLI::App& parent) {
    auto o = std::make_shared<RoundtripOptions>();
    CLI::App* app = parent.add_subcommand(
        "roundtrip", "Encode, decode and check each mesh comes back exactly (every level valid)");
    app->add_option("paths", o->inputs, "Mesh files, directories (searched recursively) or @list files")
        ->required();
    add_jobs_option(*app, o->jobs);
    app->add_option("--report", o->report,
                    "Write one JSON line per mesh: path, status, reason, faces, base_faces, vsplits, tokens, "
                    "seconds");
    app->add_flag("--json", o->json, "Print the summary as one JSON object");
    add_engine_option(*app, o->engine);
    add_bins_option(*app, o->bins);
    add_max_tokens_option(*app, o->max_tokens);
    add_repair_options(*app, o->repair);
    return {app, [o] { return run_roundtrip(*o); }};
}

}  // namespace pmtok::cli
