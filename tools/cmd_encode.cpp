// pmtok encode: one mesh to a token file.
#include <unistd.h>

#include <memory>

#include "common.hpp"
#include "pmtok/error.hpp"
#include "pmtok/token_file.hpp"

namespace pmtok::cli {
namespace {

struct EncodeCliOptions {
    RepairOptions repair;
    std::string input;
    std::string output = "-";
    uint32_t bins = 128;
    std::string engine = "fast";
    std::string scheme = "vertexregen";
    size_t max_tokens = 0;
    std::string format;  // empty: from the output extension, json for stdout
};

int run_encode(const EncodeCliOptions& o) {
    const TokenFormat format =
        !o.format.empty() ? token_format_from_string(o.format) : token_format_from_path(o.output, TokenFormat::json);
    if (o.output == "-" && format == TokenFormat::npy && ::isatty(STDOUT_FILENO))
        throw Failure(kExitUsage, "refusing to write binary npy data to a terminal; use -o FILE.npy");
    EncodeResult r =
        encode_single_mesh(o.input, with_repair(encode_options(o.bins, o.engine, o.max_tokens, o.scheme), o.repair));
    TokenFile file;
    file.vocab = Vocabulary::for_scheme(scheme_from_string(o.scheme), o.bins);
    file.source = o.input;
    // Sequences depend on the version and the engine (docs/format.md), so the file says which made it.
    file.encoder = encoder_description(engine_from_string(o.engine));
    file.tokens = std::move(r.tokens);
    file.stats = r.stats;
    file.has_stats = true;
    try {
        write_token_file(o.output, file, format);
    } catch (const Error& e) {
        throw Failure(kExitInput, with_path(o.output, e.what()));
    }
    return kExitOk;
}

}  // namespace

Command add_encode(CLI::App& parent) {
    auto o = std::make_shared<EncodeCliOptions>();
    CLI::App* app = parent.add_subcommand("encode", "Encode one mesh as tokens: <bos> M0 <sep> vsplits... <eos>");
    app->add_option("mesh", o->input, "The mesh file (.obj .ply .off .stl .gltf .glb)")->required();
    app->add_option("-o,--output", o->output, "Output token file; '-' is stdout")->capture_default_str();
    add_bins_option(*app, o->bins);
    add_engine_option(*app, o->engine);
    add_scheme_option(*app, o->scheme);
    add_max_tokens_option(*app, o->max_tokens);
    add_repair_options(*app, o->repair);
    app->add_option("--format", o->format,
                    "Token file format (default: from the output extension .json/.txt/.npy, else json)")
        ->check(CLI::IsMember({"json", "txt", "npy"}));
    return {app, [o] { return run_encode(*o); }};
}

}  // namespace pmtok::cli
