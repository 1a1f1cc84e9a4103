// pmtok stats: the compression table over a set of meshes.
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include "common.hpp"
#include "pmtok/error.hpp"

namespace pmtok::cli {
namespace {

struct StatsOptions {
    RepairOptions repair;
    std::vector<std::string> inputs;
    bool json = false;
    unsigned jobs = 1;
    uint32_t bins = 128;
    std::string engine = "fast";
    std::string scheme = "vertexregen";
    size_t max_tokens = 0;
};

int run_stats(const StatsOptions& o) {
    const EncodeOptions eo = with_repair(encode_options(o.bins, o.engine, o.max_tokens, o.scheme), o.repair);
    const std::vector<InputPath> inputs = expand_mesh_inputs(o.inputs);

    size_t accepted = 0, errors = 0, rejected_total = 0;
    size_t faces = 0, base_faces = 0, base_tokens = 0, tokens = 0, without_halfedge = 0, vsplits = 0, boundary = 0,
           dropped = 0, escapes = 0, vocabulary_size = 0;
    double ratio_sum = 0, entropy_bits = 0;
    std::map<std::string, size_t> rejected;
    StageTimes times;
    Progress progress(inputs.size());
    encode_inputs(inputs, o.jobs, eo, {}, progress, [&](const std::string& path, const CheckedEncode& c) {
        const StageTimes& t = c.result.times;
        times.read += t.read;
        times.prepare += t.prepare;
        times.simplify += t.simplify;
        times.serialize += t.serialize;
        if (c.outcome == Outcome::ok) {
            const SequenceStats& s = c.result.stats;
            ++accepted;
            faces += s.faces;
            base_faces += s.base_faces;
            base_tokens += s.base_tokens();
            tokens += s.tokens;
            without_halfedge += s.without_halfedge_tokens();
            vsplits += s.vsplits;
            boundary += s.boundary_vsplits;
            dropped += s.dropped_vsplits;
            escapes += s.escapes;
            entropy_bits += s.entropy_bits;
            vocabulary_size = s.vocabulary_size;  // one scheme and bins per run
            ratio_sum += s.meshxl_ratio();
        } else if (c.outcome == Outcome::rejected) {
            ++rejected_total;
            ++rejected[c.reason];
        } else {
            ++errors;
            progress.clear();
            print_error(outcome_reason(path, c));
        }
    });
    progress.finish();

    auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
    const double pmtok_ratio = meshxl_ratio(tokens, faces);
    const double nohe_ratio = meshxl_ratio(without_halfedge, faces);
    const double mean_faces = ratio(double(faces), double(accepted));
    const double mean_base = ratio(double(base_faces), double(accepted));
    const double base_share = ratio(double(base_tokens), double(tokens));
    const double boundary_share = ratio(double(boundary), double(vsplits));
    const bool compact = is_compact(eo.scheme);
    const double escape_share = ratio(double(escapes), double(vsplits));
    // Sums over the meshes, then one division, as the ratios above: meshes weigh by their tokens.
    SequenceStats corpus;
    corpus.faces = faces;
    corpus.tokens = tokens;
    corpus.vocabulary_size = vocabulary_size;
    corpus.entropy_bits = entropy_bits;

    if (o.json) {
        Json j;
        j["meshes"] = inputs.size();
        j["accepted"] = accepted;
        j["rejected"] = Json(rejected);  // an object even when empty
        j["rejected_total"] = rejected_total;
        j["error"] = errors;
        j["faces"] = faces;
        j["base_faces"] = base_faces;
        j["tokens"] = tokens;
        j["meshxl_tokens"] = meshxl_tokens(faces);
        j["without_halfedge_tokens"] = without_halfedge;
        j["vsplits"] = vsplits;
        j["boundary_vsplits"] = boundary;
        j["dropped_vsplits"] = dropped;
        j["meshxl"] = 1.0;
        j["pmtok"] = rounded(pmtok_ratio);
        j["pmtok_without_halfedge"] = rounded(nohe_ratio);
        j["mean_pmtok_ratio"] = rounded(ratio(ratio_sum, double(accepted)));
        j["mean_faces"] = rounded(mean_faces, 3);
        j["mean_base_faces"] = rounded(mean_base, 3);
        j["base_share"] = rounded(base_share);
        j["boundary_share"] = rounded(boundary_share);
        j["vocabulary_size"] = vocabulary_size;
        j["log2_vocabulary"] = rounded(corpus.log2_vocabulary());
        j["tokens_per_face"] = rounded(corpus.tokens_per_face());
        j["bits_per_face"] = rounded(corpus.bits_per_face());
        j["entropy_bits_per_face"] = rounded(corpus.entropy_bits_per_face());
        if (compact) {
            j["scheme"] = to_string(eo.scheme);
            j["escapes"] = escapes;
            j["escape_share"] = rounded(escape_share);
        }
        j["timing"] = to_json(times);
        print_json(j);
    } else {
        std::printf("meshes %zu, accepted %zu, rejected %zu, error %zu\n", inputs.size(), accepted, rejected_total,
                    errors);
        for (const auto& [reason, n] : rejected) std::printf("  rejected %-20s %zu\n", reason.c_str(), n);
        std::printf("\n%-32s %12s\n", "tokens relative to MeshXL", "ratio");
        std::printf("%-32s %12.4f\n", "MeshXL (9 per face)", 1.0);
        const std::string label = compact ? "pmtok (" + std::string(to_string(eo.scheme)) + " scheme)" : "pmtok";
        std::printf("%-32s %12.4f\n", label.c_str(), pmtok_ratio);
        std::printf("%-32s %12.4f\n", "pmtok without half-edge", nohe_ratio);
        std::printf("\n%-32s %12.1f\n", "mean M faces", mean_faces);
        std::printf("%-32s %12.1f\n", "mean M0 faces", mean_base);
        std::printf("%-32s %11.2f%%\n", "M0 share of tokens", 100 * base_share);
        std::printf("%-32s %11.2f%%\n", "boundary vsplit share", 100 * boundary_share);
        if (compact) std::printf("%-32s %11.2f%%\n", "escaped t share", 100 * escape_share);
        std::printf("\n%-32s %12.4f\n", "tokens per face", corpus.tokens_per_face());
        std::printf("%-32s %12.4f\n", "log2 vocabulary", corpus.log2_vocabulary());
        std::printf("%-32s %12.4f\n", "bits per face", corpus.bits_per_face());
        std::printf("%-32s %12.4f\n", "entropy bits per face", corpus.entropy_bits_per_face());
        std::printf("\n%-32s %12.3f\n", "time read (s)", times.read);
        std::printf("%-32s %12.3f\n", "time prepare (s)", times.prepare);
        std::printf("%-32s %12.3f\n", "time simplify (s)", times.simplify);
        std::printf("%-32s %12.3f\n", "time serialize (s)", times.serialize);
        std::fflush(stdout);
    }
    return errors ? kExitInput : kExitOk;
}

}  // namespace

Command add_stats(CLI::App& parent) {
    auto o = std::make_shared<StatsOptions>();
    CLI::App* app = parent.add_subcommand(
        "stats", "Compression table over meshes: tokens relative to MeshXL, M0 and boundary shares");
    app->add_option("paths", o->inputs, "Mesh files, directories (searched recursively) or @list files")->required();
    app->add_flag("--json", o->json, "Print one JSON object");
    add_jobs_option(*app, o->jobs);
    add_bins_option(*app, o->bins);
    add_engine_option(*app, o->engine);
    add_scheme_option(*app, o->scheme);
    add_max_tokens_option(*app, o->max_tokens);
    add_repair_options(*app, o->repair);
    return {app, [o] { return run_stats(*o); }};
}

}  // namespace pmtok::cli
