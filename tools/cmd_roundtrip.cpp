// pmtok roundtrip: encode every mesh, decode the tokens, and check the result is the input exactly.

#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>

#include "common.hpp"
#include "pmtok/atomic_file.hpp"
#include "pmtok/error.hpp"

namespace pmtok::cli {
namespace {

struct RoundtripOptions {
    RepairOptions repair;
    std::vector<std::string> inputs;
    unsigned jobs = 1;
    std::string report;
    bool json = false;
    std::string engine = "fast";
    std::string scheme = "vertexregen";
    uint32_t bins = 128;
    size_t max_tokens = 0;
};

Json report_line(const std::string& path, const CheckedEncode& c) {
    Json j;
    j["path"] = path;
    j["status"] = c.ok() ? "exact" : to_string(c.outcome);
    const std::string reason = outcome_reason(path, c);
    if (reason.empty()) j["reason"] = nullptr;
    else j["reason"] = reason;
    const bool encoded = c.outcome == Outcome::ok || c.outcome == Outcome::mismatch;
    const SequenceStats& stats = encoded ? c.result.stats : SequenceStats{};
    j["faces"] = encoded ? stats.faces : c.result.prepared.report.faces_in;
    j["base_faces"] = stats.base_faces;
    j["vsplits"] = stats.vsplits;
    j["tokens"] = stats.tokens;
    j["seconds"] = rounded(c.seconds);
    if (c.outcome == Outcome::rejected && !c.detail.empty()) j["detail"] = c.detail;
    if (stats.dropped_vsplits) j["dropped_vsplits"] = stats.dropped_vsplits;
    return j;
}

int run_roundtrip(const RoundtripOptions& o) {
    const EncodeOptions eo = with_repair(encode_options(o.bins, o.engine, o.max_tokens, o.scheme), o.repair);
    const std::vector<InputPath> inputs = expand_mesh_inputs(o.inputs);
    CheckOptions check;
    check.verify = true;

    // The report is written line by line under a temporary name and renamed when complete.
    std::optional<AtomicFileWriter> report;
    try {
        if (!o.report.empty()) report.emplace(o.report);
    } catch (const Error& e) {
        throw Failure(kExitInput, e.what());
    }

    size_t exact = 0, mismatch = 0, errors = 0, tokens = 0, faces = 0, rejected_total = 0;
    std::map<std::string, size_t> rejected;
    double seconds = 0;
    Progress progress(inputs.size());
    try {
        encode_inputs(inputs, o.jobs, eo, check, progress, [&](const std::string& path, const CheckedEncode& c) {
            seconds += c.seconds;
            switch (c.outcome) {
                case Outcome::ok:
                    ++exact;
                    tokens += c.result.stats.tokens;
                    faces += c.result.stats.faces;
                    break;
                case Outcome::rejected:
                    ++rejected_total;
                    ++rejected[c.reason];
                    break;
                case Outcome::mismatch:
                    ++mismatch;
                    progress.clear();
                    print_error(path + ": mismatch: " + outcome_reason(path, c));
                    break;
                default:
                    ++errors;
                    progress.clear();
                    print_error(outcome_reason(path, c));
                    break;
            }
            if (report) report->write(report_line(path, c).dump(-1, ' ', false, Json::error_handler_t::replace) + '\n');
        });
        progress.finish();
        if (report) report->commit();
    } catch (const Error& e) {  // the report could not be written
        throw Failure(kExitInput, e.what());
    }

    const double compression = meshxl_ratio(tokens, faces);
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
    CLI::App* app =
        parent.add_subcommand("roundtrip", "Encode, decode and check each mesh comes back exactly (every level valid)");
    app->add_option("paths", o->inputs, "Mesh files, directories (searched recursively) or @list files")->required();
    add_jobs_option(*app, o->jobs);
    app->add_option("--report", o->report,
                    "Write one JSON line per mesh: path, status, reason, faces, base_faces, vsplits, tokens, "
                    "seconds");
    app->add_flag("--json", o->json, "Print the summary as one JSON object");
    add_engine_option(*app, o->engine);
    add_scheme_option(*app, o->scheme);
    add_bins_option(*app, o->bins);
    add_max_tokens_option(*app, o->max_tokens);
    add_repair_options(*app, o->repair);
    return {app, [o] { return run_roundtrip(*o); }};
}

}  // namespace pmtok::cli
