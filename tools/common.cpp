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

#include "pmtok/error.hpp"
#include "pmtok/io.hpp"
#include "util/stopwatch.hpp"

namespace pmtok::cli {

namespace fs = std::filesystem;
using Clock = SteadyClock;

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
        ->check(CLI::IsMember({"fast", "cgal"}))
        ->capture_default_str();
}

CLI::Option* add_jobs_option(CLI::App& app, unsigned& jobs) {
    jobs = default_jobs();
    return app.add_option("-j,--jobs", jobs, "Worker threads (default: hardware threads)")
        ->check(CLI::Range(1u, 1024u));
}

CLI::Option* add_max_tokens_option(CLI::App& app, size_t& max_tokens) {
    return app.add_option("--max-tokens", max_tokens,
                          "Keep M0 and the longest prefix of whole vsplits that fits (0: no limit)")
        ->capture_default_str();
}

unsigned default_jobs() { return std::max(1u, std::thread::hardware_concurrency()); }

void add_repair_options(CLI::App& app, RepairOptions& repair) {
    app.add_flag("--repair", repair.enabled,
                 "Remove the fewest faces needed to make a non-manifold mesh usable (never duplicates vertices)");
    app.add_option("--repair-max", repair.max, "Largest share of faces a repair may remove")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
}

EncodeOptions encode_options(uint32_t bins, const std::string& engine, size_t max_tokens) {
    EncodeOptions o;
    o.bins = bins;
    o.engine = engine_from_string(engine);
    o.max_tokens = max_tokens;
    return o;
}

// ---- inputs --------------------------------------------------------------------------------------

namespace {

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string trim(const std::string& s) {
    size_t b = 0, e = s.size();
    while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
    while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
    return s.substr(b, e - b);
}

void expand_one(const std::string& arg, bool allow_list, std::vector<Input>& out) {
    if (allow_list && arg.size() > 1 && arg[0] == '@') {
        const std::string list = arg.substr(1);
        std::ifstream in(list);
        if (!in || fs::is_directory(list)) {
            out.push_back({list, list + ": cannot read the input list"});
            return;
        }
        std::string line;
        while (std::getline(in, line)) {
            line = trim(line);
            if (line.empty() || line[0] == '#') continue;
            expand_one(line, false, out);
        }
        if (in.bad()) out.push_back({list, list + ": error while reading the input list"});
        return;
    }
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
        std::vector<std::string> found;
        fs::recursive_directory_iterator it(arg, fs::directory_options::skip_permission_denied, ec), end;
        for (; !ec && it != end; it.increment(ec)) {
            std::error_code ec2;
            if (it->is_regular_file(ec2) && is_mesh_path(it->path().string())) found.push_back(it->path().string());
        }
        if (ec) {
            out.push_back({arg, arg + ": cannot list the directory: " + ec.message()});
            return;
        }
        std::sort(found.begin(), found.end());
        for (std::string& p : found) out.push_back({std::move(p), {}});
        return;
    }
    out.push_back({arg, {}});
}

}  // namespace

bool is_mesh_path(const std::string& path) {
    const std::string ext = lower(fs::path(path).extension().string());
    return ext == ".obj" || ext == ".ply" || ext == ".off" || ext == ".stl" || ext == ".gltf" || ext == ".glb";
}

std::vector<Input> expand_inputs(const std::vector<std::string>& args) {
    std::vector<Input> out;
    for (const std::string& a : args) expand_one(a, true, out);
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

// ---- one mesh ------------------------------------------------------------------------------------

const char* to_string(MeshOutcome::Status status) {
    switch (status) {
        case MeshOutcome::Status::exact: return "exact";
        case MeshOutcome::Status::accepted: return "accepted";
        case MeshOutcome::Status::rejected: return "rejected";
        case MeshOutcome::Status::mismatch: return "mismatch";
        case MeshOutcome::Status::error: return "error";
    }
    return "error";
}

MeshOutcome encode_outcome(const std::string& path, const EncodeOptions& options, bool verify) {
    MeshOutcome o;
    o.path = path;
    const auto start = Clock::now();
    auto finish = [&] { o.seconds = seconds_since(start); };
    EncodeResult r;
    try {
        std::error_code ec;
        if (fs::is_directory(path, ec)) throw Error(ErrorKind::io, path + ": is a directory");
        r = encode_file(path, options);
    } catch (const Error& e) {
        if (e.kind() == ErrorKind::too_long) {
            o.status = MeshOutcome::Status::rejected;
            o.reason = "too_long";
            o.detail = with_path(path, e.what());
        } else {
            o.status = MeshOutcome::Status::error;
            o.reason = with_path(path, e.what());
        }
        finish();
        return o;
    } catch (const std::bad_alloc&) {
        o.status = MeshOutcome::Status::error;
        o.reason = path + ": out of memory";
        finish();
        return o;
    } catch (const std::exception& e) {
        o.status = MeshOutcome::Status::error;
        o.reason = path + ": internal error: " + e.what();
        finish();
        return o;
    }
    o.times = r.times;
    o.faces_in = r.prepared.report.faces_in;
    if (!r.accepted()) {
        o.status = MeshOutcome::Status::rejected;
        o.reason = pmtok::to_string(r.prepared.rejection);
        o.detail = r.prepared.detail;
        finish();
        return o;
    }
    o.stats = r.stats;
    o.status = MeshOutcome::Status::accepted;
    if (verify) {
        try {
            const Vocabulary vocab = Vocabulary::reference(options.bins);
            const QuantizedMesh expected =
                r.stats.truncated() ? reconstruct(r.progressive, r.stats.vsplits) : r.prepared.mesh;
            const VerifyResult v = verify_roundtrip(r.tokens, vocab, expected);
            o.status = v.exact ? MeshOutcome::Status::exact : MeshOutcome::Status::mismatch;
            if (!v.exact) o.reason = v.problem.empty() ? "the decoded mesh differs" : v.problem;
        } catch (const Error& e) {  // our own sequence does not replay: that is a mismatch
            o.status = MeshOutcome::Status::mismatch;
            o.reason = e.what();
        } catch (const std::bad_alloc&) {  // no verdict on the sequence
            o.status = MeshOutcome::Status::error;
            o.reason = path + ": out of memory while verifying";
        } catch (const std::exception& e) {
            o.status = MeshOutcome::Status::error;
            o.reason = path + ": internal error while verifying: " + e.what();
        }
    }
    finish();
    return o;
}

void encode_inputs(const std::vector<Input>& inputs, unsigned jobs, const EncodeOptions& options, bool verify,
                   Progress& progress, const std::function<void(const MeshOutcome&)>& in_order) {
    parallel_map<MeshOutcome>(
        inputs.size(), jobs,
        [&](size_t i) {
            MeshOutcome m;
            if (!inputs[i].error.empty()) {
                m.path = inputs[i].path;
                m.status = MeshOutcome::Status::error;
                m.reason = inputs[i].error;
            } else {
                m = encode_outcome(inputs[i].path, options, verify);
            }
            progress.tick(m.status == MeshOutcome::Status::rejected);
            return m;
        },
        [&](size_t, const MeshOutcome& m) { in_order(m); });
}

// ---- mesh output ---------------------------------------------------------------------------------

std::vector<size_t> level_faces(const ProgressiveMesh& pm) {
    std::vector<size_t> faces(pm.splits.size() + 1);
    faces[0] = pm.base.faces.size();
    for (size_t k = 0; k < pm.splits.size(); ++k) faces[k + 1] = faces[k] + pm.splits[k].faces_added();
    return faces;
}

size_t finest_level_within(const std::vector<size_t>& level_faces, size_t max_faces) {
    const auto it = std::upper_bound(level_faces.begin(), level_faces.end(), max_faces);
    return it == level_faces.begin() ? 0 : size_t(it - level_faces.begin()) - 1;
}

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
    const MeshFormat f = format_from_path(path);
    if (f != MeshFormat::obj && f != MeshFormat::ply && f != MeshFormat::off && f != MeshFormat::stl &&
        f != MeshFormat::glb)
        throw Failure(kExitUsage, path + ": unknown output mesh format (use .obj .ply .off .stl or .glb)");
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

Json to_json(const CleanReport& r) {
    Json j;
    j["vertices_in"] = r.vertices_in;
    j["faces_in"] = r.faces_in;
    j["vertices_merged"] = r.vertices_merged;
    j["degenerate_faces"] = r.degenerate_faces;
    j["duplicate_faces"] = r.duplicate_faces;
    j["opposite_faces"] = r.opposite_faces;
    j["unreferenced_vertices"] = r.unreferenced_vertices;
    j["faces_flipped"] = r.faces_flipped;
    j["faces_removed_by_repair"] = r.faces_removed_by_repair;
    j["vertices_out"] = r.vertices_out;
    j["faces_out"] = r.faces_out;
    j["components"] = r.components;
    j["boundary_edges"] = r.boundary_edges;
    j["boundary_loops"] = r.boundary_loops;
    j["euler_characteristic"] = r.euler_characteristic;
    return j;
}

Json to_json(const SequenceStats& s) {
    Json j = Json::parse(s.to_json());
    j["meshxl_ratio"] = rounded(s.meshxl_ratio());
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

}  // namespace pmtok::cli
