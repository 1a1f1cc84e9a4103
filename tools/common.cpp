#include "common.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "pmtok/error.hpp"
#include "pmtok/io.hpp"

namespace pmtok::cli {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

void print_error(const std::string& message) {
    std::cout.flush();
    std::cerr << "pmtok: " << message << '\n';
    std::cerr.flush();
}

std::string with_path(const std::string& path, const std::string& message) {
    if (message.compare(0, path.size(), path) == 0) return message;
    return path + ": " + message;
}

// ---- options -------------------------------------------------------------------------------------

CLI::Option* add_bins_option(CLI::App& app, uint32_t& bins) {
    return app.add_option("--bins", bins, "Quantization bins per axis")
        ->check(CLI::Range(kMinBins, kMaxBins))
        ->capture_default_str();
}

CLI::Option* add_engine_option(CLI::App& app, std::string& engine) {
    return app.add_option("--engine", engine, "Simplification engine")
        ->check(CLI::IsMember({"fast", "cgal", "reference"}))
        ->capture_default_str();
}

CLI::Option* add_scheme_option(CLI::App& app, std::string& scheme) {
    return app
        .add_option("--scheme", scheme, "Token scheme: vertexregen (the paper's layout), compact, compact-v2 (1.0.0's compact) or compact-v1 (0.3.0's compact; docs/format.md)")
        ->check(CLI::IsMember({"vertexregen", "compact", "compact-v1", "compact-v2"}))
        ->capture_default_str();
}

CLI::Option* add_jobs_option(CLI::App& app, unsigned& jobs) {
    jobs = default_jobs();
    return app.add_option("-j,--jobs", jobs, "Worker threads (default: hardware threads)")
        ->check(CLI::Range(1u, 1024u));
}

CLI::Option* add_max_tokens_option(CLI::App& app, size_t& max_tokens) {
    return app
        .add_option("--max-tokens", max_tokens,
                    "Keep M0 and the longest prefix of whole vsplits that fits (0: no limit)")
        ->capture_default_str();
}

unsigned default_jobs() { return std::max(1u, std::thread::hardware_concurrency()); }

void add_repair_options(CLI::App& app, RepairOptions& repair) {
    // A flag with an optional value: --repair means --repair=cut.
    app.add_flag("--repair{cut}", repair.method,
                 "Repair meshes cleaning rejects: cut (default; cut non-manifold elements, give each cut-off "
                 "part its own vertices one grid cell away, remove no face) or remove (remove the fewest faces)")
        ->check(CLI::IsMember({to_string(RepairMethod::cut), to_string(RepairMethod::remove)}));
    app.add_option("--repair-max", repair.max, "Largest share of faces a repair may remove")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
}

EncodeOptions with_repair(EncodeOptions o, const RepairOptions& repair) {
    o.repair = !repair.method.empty();
    if (o.repair && !parse_repair_method(repair.method, o.repair_method))
        throw Failure(kExitUsage, "--repair: unknown method " + repair.method + " (use cut or remove)");
    if (o.repair && o.engine == Engine::reference)  // the library refuses it too, per mesh
        throw Failure(kExitUsage, "--repair: not available with --engine reference (it cleans as the reference does)");
    o.repair_max = repair.max;
    return o;
}

EncodeResult encode_single_mesh(const std::string& path, const EncodeOptions& options) {
    check_single_mesh_path(path);
    EncodeResult r;
    try {
        r = encode_file(path, options);
    } catch (const Error& e) {
        if (e.kind() == ErrorKind::too_long)
            throw Failure(kExitRejected,
                          with_path(path, std::string("rejected: --max-tokens ") + std::to_string(options.max_tokens) +
                                              " cannot hold the base mesh M0 (" + e.what() + ")"));
        throw Failure(kExitInput, with_path(path, e.what()));
    }
    if (!r.accepted())
        throw Failure(kExitRejected, path + ": rejected: " + to_string(r.prepared.rejection) +
                                         (r.prepared.detail.empty() ? "" : " (" + r.prepared.detail + ")"));
    return r;
}

EncodeOptions encode_options(uint32_t bins, const std::string& engine, size_t max_tokens, const std::string& scheme) {
    EncodeOptions o;
    o.bins = bins;
    o.engine = engine_from_string(engine);
    o.scheme = scheme_from_string(scheme);
    o.max_tokens = max_tokens;
    return o;
}

// ---- inputs --------------------------------------------------------------------------------------

std::vector<InputPath> expand_mesh_inputs(const std::vector<std::string>& args) {
    std::vector<InputPath> out = expand_inputs(args);
    if (out.empty()) throw Failure(kExitInput, "no mesh files found in the inputs");
    return out;
}

void check_single_mesh_path(const std::string& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) throw Failure(kExitInput, path + ": is a directory, expected a mesh file");
}

// ---- progress ------------------------------------------------------------------------------------

Progress::Progress(size_t total)
    : total_(total), enabled_(total > 1 && ::isatty(STDERR_FILENO)), start_(Clock::now()), last_draw_() {
    if (enabled_) draw(true);
}

Progress::~Progress() { finish(); }

void Progress::tick(bool rejected) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (rejected) ++rejected_;
    draw(done_ == total_);
}

void Progress::set(size_t done, size_t rejected) {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = done;
    rejected_ = rejected;
    draw(done_ == total_);
}

void Progress::clear() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!enabled_ || finished_) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    last_draw_ = {};
}

void Progress::finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!enabled_ || finished_) return;
    finished_ = true;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
}

namespace {
std::string duration_text(double s) {
    if (!std::isfinite(s)) return "?";
    const long t = long(std::llround(s));
    char buf[32];
    if (t < 60) std::snprintf(buf, sizeof buf, "%lds", t);
    else if (t < 3600) std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
    else std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
    return buf;
}
}  // namespace

void Progress::draw(bool force) {
    if (!enabled_ || finished_) return;
    const auto now = Clock::now();
    if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? double(done_) / elapsed : 0;
    const double eta = rate > 0 ? double(total_ - done_) / rate : NAN;
    const int width = int(std::to_string(total_).size()) + 1;  // "[ 120/300]"
    std::fprintf(stderr, "\r[%*zu/%zu] %.1f meshes/s ETA %s rejected %zu\033[K", width, done_, total_, rate,
                 done_ ? duration_text(eta).c_str() : "?", rejected_);
    std::fflush(stderr);
}

// ---- many meshes ---------------------------------------------------------------------------------

void encode_inputs(const std::vector<InputPath>& inputs, unsigned jobs, const EncodeOptions& options,
                   const CheckOptions& check, Progress& progress,
                   const std::function<void(const std::string& path, const CheckedEncode&)>& in_order) {
    encode_files_checked(inputs, jobs, options, check, [&](size_t i, CheckedEncode& c) {
        progress.tick(c.outcome == Outcome::rejected);
        in_order(inputs[i].path, c);
    });
}

std::string outcome_reason(const std::string& path, const CheckedEncode& c) {
    switch (c.outcome) {
        case Outcome::ok: return {};
        case Outcome::mismatch: return c.detail;
        case Outcome::error: return with_path(path, c.detail);
        default: return c.reason;
    }
}

// ---- mesh output ---------------------------------------------------------------------------------

// Grid coordinates as doubles, for --grid.
Mesh grid_mesh(const QuantizedMesh& q) {
    Mesh m;
    m.positions.reserve(q.positions.size());
    for (const GridPoint& p : q.positions) m.positions.push_back({double(p[0]), double(p[1]), double(p[2])});
    m.faces = q.faces;
    return m;
}

// Checks that `path` names a mesh format write_mesh writes; a usage error otherwise.
void check_mesh_output(const std::string& path) {
    if (!is_writable(format_from_path(path)))
        throw Failure(kExitUsage, path + ": unknown output mesh format (use " + writable_extensions() + ")");
}

void write_output_mesh(const std::string& path, const QuantizedMesh& q, bool grid) {
    try {
        write_mesh(path, grid ? grid_mesh(q) : dequantize(q));
    } catch (const Error& e) {
        throw Failure(e.kind() == ErrorKind::invalid_argument ? kExitUsage : kExitInput, with_path(path, e.what()));
    }
}

// ---- JSON ----------------------------------------------------------------------------------------

void print_json(const Json& j) {
    std::cout << j.dump(2, ' ', false, Json::error_handler_t::replace) << '\n';
    std::cout.flush();
}

double rounded(double x, int digits) {
    if (!std::isfinite(x)) return x;
    const double scale = std::pow(10.0, digits);
    return std::round(x * scale) / scale;
}

Json to_json(const std::vector<Field>& fields) {
    Json j;
    for (const Field& f : fields) {
        if (f.integer) j[f.name] = int64_t(f.value);
        else j[f.name] = rounded(f.value);
    }
    return j;
}

Json to_json(const StageTimes& t) {
    Json j;
    j["read"] = rounded(t.read);
    j["prepare"] = rounded(t.prepare);
    j["simplify"] = rounded(t.simplify);
    j["serialize"] = rounded(t.serialize);
    return j;
}

void check_given_scheme(const std::string& input, const TokenFile& file, const CLI::Option* scheme_opt,
                        const std::string& scheme) {
    if (scheme_opt->count() == 0 || scheme_from_string(scheme) == file.vocab.scheme) return;
    const std::optional<Scheme> named = scheme_of(file.tokens);
    const std::string why = named == file.vocab.scheme ? " (token 0 is its <bos>)" : " (its vocabulary says so)";
    throw Failure(kExitUsage, input + ": the tokens are " + to_string(file.vocab.scheme) + why + ", but --scheme " +
                                  scheme + " was given");
}

}  // namespace pmtok::cli
