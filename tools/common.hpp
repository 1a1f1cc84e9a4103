// Shared pieces of the pmtok command-line tool: exit codes, error messages, input expansion, a
// parallel loop over inputs, the progress line, common options and JSON helpers.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstddef>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "pmtok/pipeline.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/progressive.hpp"
#include "pmtok/tokens.hpp"
#include "util/parallel_map.hpp"

namespace pmtok::cli {

using Json = nlohmann::ordered_json;

// Exit codes of every subcommand.
enum ExitCode : int {
    kExitOk = 0,
    kExitUsage = 1,     // command-line parse errors, bad option values
    kExitInput = 2,     // an input cannot be read or an output cannot be written
    kExitRejected = 3,  // the single input mesh was rejected
    kExitMismatch = 4,  // verification failed
};

// Ends a command with an exit code; `what()` is the message without the "pmtok: " prefix.
class Failure : public std::runtime_error {
public:
    Failure(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
    int code() const { return code_; }

private:
    int code_;
};

// Prints "pmtok: <message>" on stderr.
void print_error(const std::string& message);
// `message` if it already starts with `path`, else "path: message".
std::string with_path(const std::string& path, const std::string& message);

// A subcommand: its CLI11 app and what runs when it was chosen.
struct Command {
    CLI::App* app = nullptr;
    std::function<int()> run;
};
Command add_info(CLI::App& parent);
Command add_encode(CLI::App& parent);
Command add_decode(CLI::App& parent);
Command add_roundtrip(CLI::App& parent);
Command add_stats(CLI::App& parent);
Command add_lod(CLI::App& parent);
Command add_dataset(CLI::App& parent);  // tools/cmd_dataset.cpp

// ---- options shared by several subcommands -----------------------------------------------------
CLI::Option* add_bins_option(CLI::App& app, uint32_t& bins);
CLI::Option* add_engine_option(CLI::App& app, std::string& engine);
CLI::Option* add_jobs_option(CLI::App& app, unsigned& jobs);
CLI::Option* add_max_tokens_option(CLI::App& app, size_t& max_tokens);
// --repair and --repair-max, for the commands that encode.
struct RepairOptions {
    bool enabled = false;
    double max = 0.05;
};
void add_repair_options(CLI::App& app, RepairOptions& repair);
inline EncodeOptions with_repair(EncodeOptions o, const RepairOptions& repair) {
    o.repair = repair.enabled;
    o.repair_max = repair.max;
    return o;
}
unsigned default_jobs();

// ---- inputs --------------------------------------------------------------------------------------
// One input of a multi-mesh command. `error` is set when the argument itself is broken (an unreadable
// @list file or directory); a missing mesh file is left to the reader, which names the problem.
struct Input {
    std::string path;
    std::string error;
};

// True when the path ends in a mesh extension pmtok reads (.obj .ply .off .stl .gltf .glb, any case).
bool is_mesh_path(const std::string& path);

// Expands arguments in order: a directory becomes its mesh files (recursively, sorted by path), "@FILE"
// the paths listed in FILE (one per line; blank lines and lines starting with '#' are skipped; each
// expanded like an argument), anything else is taken as a mesh path.
std::vector<Input> expand_inputs(const std::vector<std::string>& args);

// A mesh path for single-mesh commands: rejects a directory with exit code 2.
void check_single_mesh_path(const std::string& path);

// ---- the progress line ---------------------------------------------------------------------------
// "\r[ 120/300] 40.1 meshes/s ETA 4s rejected 12" on stderr, only when stderr is a terminal and there
// is more than one input; redrawn at most ten times a second, erased by finish().
class Progress {
public:
    explicit Progress(size_t total);
    ~Progress();
    void tick(bool rejected);
    // Erases the line so other output can be printed; the next tick draws it again.
    void clear();
    void finish();

private:
    void draw(bool force);
    std::mutex mutex_;
    size_t total_, done_ = 0, rejected_ = 0;
    bool enabled_, finished_ = false;
    std::chrono::steady_clock::time_point start_, last_draw_;
};

// ---- encoding one mesh of many -------------------------------------------------------------------
// The outcome of encoding one input, without the heavy data.
struct MeshOutcome {
    enum class Status { exact, accepted, rejected, mismatch, error };
    std::string path;
    Status status = Status::error;
    std::string reason;  // rejection reason (to_string(Rejection) or "too_long"), or the problem
    std::string detail;
    size_t faces_in = 0;  // faces as read
    SequenceStats stats;  // when accepted
    StageTimes times;
    double seconds = 0;
};
const char* to_string(MeshOutcome::Status status);

// encode_file with errors and rejections turned into outcomes; with verify, also the round trip.
MeshOutcome encode_outcome(const std::string& path, const EncodeOptions& options, bool verify);

// encode_outcome for every input on `jobs` threads (an input that failed to expand is an error
// outcome), ticking `progress`; in_order receives the outcomes in input order, one at a time.
void encode_inputs(const std::vector<Input>& inputs, unsigned jobs, const EncodeOptions& options, bool verify,
                   Progress& progress, const std::function<void(const MeshOutcome&)>& in_order);

// ---- levels of detail ----------------------------------------------------------------------------
// Face count of every level M0..Mn: each split adds one face per existing side.
std::vector<size_t> level_faces(const ProgressiveMesh& pm);
// The finest level with at most `max_faces` faces (M0 when even M0 has more), of level_faces' output.
size_t finest_level_within(const std::vector<size_t>& level_faces, size_t max_faces);

// ---- mesh output ---------------------------------------------------------------------------------
// Grid coordinates as doubles (for --grid).
Mesh grid_mesh(const QuantizedMesh& q);
// Throws Failure(kExitUsage) unless the extension names a format write_mesh writes.
void check_mesh_output(const std::string& path);
// Writes the mesh dequantized to [-1, 1] (or on the grid); Failure(kExitInput) when it cannot.
void write_output_mesh(const std::string& path, const QuantizedMesh& q, bool grid);

// ---- JSON ----------------------------------------------------------------------------------------
void print_json(const Json& j);  // pretty-printed on stdout, newline at the end
Json to_json(const CleanReport& r);
Json to_json(const SequenceStats& s);
Json to_json(const StageTimes& t);
// A double rounded to `digits` decimals, for stable output.
double rounded(double x, int digits = 6);

EncodeOptions encode_options(uint32_t bins, const std::string& engine, size_t max_tokens);

}  // namespace pmtok::cli
