#include "pmtok/dataset.hpp"

#include <nlohmann/json.hpp>

#include <exception>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "pmtok/error.hpp"
#include "pmtok/io.hpp"
#include "pmtok/pipeline.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/token_file.hpp"
#include "util/atomic_file.hpp"
#include "util/json_depth.hpp"
#include "util/parallel_map.hpp"
#include "util/stopwatch.hpp"

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace pmtok {
namespace {

constexpr uint64_t kFnvOffset = 0xcbf29ce484222325ULL, kFnvPrime = 0x100000001b3ULL;

uint64_t fnv1a(const void* data, size_t n, uint64_t h = kFnvOffset) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * kFnvPrime;
    return h;
}

std::string hex(uint64_t x) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(x));
    return buf;
}

[[noreturn]] void io_error(const std::string& path, const std::string& what) {
    throw Error(ErrorKind::io, path + ": " + what);
}

// A JSON text an earlier run wrote (run.json, a manifest line); `what` names it in the error when
// it is damaged. Depth is checked first: a recursive parser overflows its stack on deep nesting.
Json parse_stored(const std::string& text, const std::string& path, const char* what) {
    try {
        if (json_depth_within(text)) return Json::parse(text);
    } catch (const Json::exception&) {
    }
    io_error(path, std::string("unreadable ") + what);
}

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) io_error(path, "cannot open");
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string shard_name(const char* kind, size_t shard, const char* ext) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s-%05zu.%s", kind, shard, ext);
    return buf;
}

struct Unit {
    size_t input;
    uint32_t variant;
};

struct Outcome {
    Json line;  // the manifest line, without shard and index
    std::vector<Token> tokens;
    bool ok = false;
    size_t faces = 0;
};

Outcome process(const std::string& path, uint32_t variant, const DatasetOptions& o, const Vocabulary& vocab) {
    Outcome out;
    Json& j = out.line;
    j["input"] = path;
    j["variant"] = variant;
    auto finish = [&](const char* status, const std::string& reason) {
        j["status"] = status;
        j["reason"] = reason;
        return std::move(out);
    };
    try {
        const uint64_t hash = content_hash(path);
        j["hash"] = hex(hash);
        const Mesh mesh = read_mesh(path);
        j["faces_read"] = mesh.faces.size();
        if (o.max_faces && mesh.faces.size() > o.max_faces) return finish("skipped", "max_faces");
        PrepareOptions po(o.bins);
        po.augmentation = random_augmentation(o.seed, hash, variant);
        po.repair = o.repair;
        po.repair_max = o.repair_max;
        const Prepared p = prepare(mesh, po);
        j["repair_removed"] = p.report.faces_removed_by_repair;
        if (!p.accepted()) {
            j["detail"] = p.detail;
            return finish("rejected", to_string(p.rejection));
        }
        const ProgressiveMesh pm = simplify(p.mesh, o.engine);
        SequenceStats st;
        try {
            out.tokens = serialize(pm, vocab, o.max_tokens, &st);
        } catch (const Error& e) {
            if (e.kind() != ErrorKind::too_long) throw;
            j["detail"] = e.what();
            return finish("rejected", "too_long");
        }
        j["faces"] = st.faces;
        j["base_faces"] = st.base_faces;
        j["vsplits"] = st.vsplits;
        j["tokens"] = st.tokens;
        j["truncated"] = st.truncated();
        if (o.verify) {
            const QuantizedMesh expected = st.truncated() ? reconstruct(pm, st.vsplits) : p.mesh;
            const VerifyResult v = verify_roundtrip(out.tokens, vocab, expected);
            if (!v.exact) {
                out.tokens.clear();
                j["detail"] = v.problem;
                return finish("error", "verify_failed");
            }
        }
        out.ok = true;
        out.faces = st.faces;
        return finish("ok", "");
    } catch (const Error& e) {
        out.tokens.clear();
        j["detail"] = e.what();
        return finish("error", to_string(e.kind()));
    } catch (const std::bad_alloc&) {  // one mesh too big for this machine: the run goes on
        out.tokens.clear();
        j["detail"] = path + ": out of memory";
        return finish("error", "out_of_memory");
    } catch (const std::exception& e) {
        out.tokens.clear();
        j["detail"] = path + ": internal error: " + e.what();
        return finish("error", "internal");
    }
}

// A manifest line. Paths are bytes, JSON is UTF-8: bytes that are not UTF-8 become U+FFFD.
std::string json_line(const Json& line) { return line.dump(-1, ' ', false, Json::error_handler_t::replace) + "\n"; }

// Everything that changes the output bytes; a rerun must match it to reuse shards.
Json run_identity(const std::vector<std::string>& inputs, const DatasetOptions& o) {
    uint64_t h = kFnvOffset;
    for (const std::string& s : inputs) h = fnv1a(s.data(), s.size() + 1, h);  // with the NUL as separator
    Json j;
    j["format"] = "pmtok.dataset";
    j["version"] = 1;
    j["pmtok"] = PMTOK_VERSION;  // the sequences may change between versions (docs/format.md)
    j["inputs"] = inputs.size();
    j["inputs_hash"] = hex(h);
    j["bins"] = o.bins;
    j["engine"] = to_string(o.engine);
    j["max_faces"] = o.max_faces;
    j["max_tokens"] = o.max_tokens;
    j["shard_size"] = o.shard_size;
    j["slice"] = std::to_string(o.slice) + "/" + std::to_string(o.slices);
    j["variants"] = o.variants;
    j["seed"] = o.seed;
    j["repair"] = o.repair;
    j["repair_max"] = o.repair_max;
    j["verify"] = o.verify;
    return j;
}

void count(DatasetSummary& s, const Json& line) {
    const std::string status = line["status"];
    ++s.status[status];
    if (status != "ok") {
        ++s.reasons[line["reason"].get<std::string>()];
        return;
    }
    ++s.sequences;
    s.tokens += line["tokens"].get<size_t>();
    s.faces += line["faces"].get<size_t>();
    s.truncated += line["truncated"].get<bool>();
}

}  // namespace

uint64_t content_hash(const std::string& path) {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) io_error(path, "cannot open");
    uint64_t h = kFnvOffset;
    char buf[1 << 16];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) h = fnv1a(buf, n, h);
    std::fclose(f);
    return h;
}

DatasetSummary build_dataset(const std::vector<std::string>& inputs, const std::string& out_dir,
                             const DatasetOptions& o, const std::function<void(const DatasetProgress&)>& progress) {
    if (o.slices == 0 || o.slice >= o.slices)
        throw Error(ErrorKind::invalid_argument, "slice " + std::to_string(o.slice) + "/" + std::to_string(o.slices) +
                                                     ": need 0 <= K < N");
    if (o.shard_size == 0) throw Error(ErrorKind::invalid_argument, "shard size must be positive");
    if (o.variants == 0) throw Error(ErrorKind::invalid_argument, "variants must be at least 1");
    const Vocabulary vocab = Vocabulary::reference(o.bins);
    const auto start = SteadyClock::now();
    auto elapsed = [&] { return seconds_since(start); };

    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (!fs::is_directory(out_dir)) io_error(out_dir, "cannot create the output directory");

    const Json identity = run_identity(inputs, o);
    const std::string run_path = (fs::path(out_dir) / "run.json").string();
    if (fs::exists(run_path)) {
        const Json previous = parse_stored(read_text(run_path), run_path, "run description");
        if (previous != identity)
            throw Error(ErrorKind::invalid_argument, out_dir + ": holds a run with other inputs or options (" +
                                                         run_path + "); use another directory or remove it");
    } else {
        write_file_atomically(run_path, identity.dump(2) + "\n");
    }
    // Leftovers of a killed run of this very job (a refused run above must not touch them: they may
    // belong to a live one).
    for (const auto& entry : fs::directory_iterator(out_dir))
        if (is_temporary_name(entry.path().filename().string())) fs::remove(entry.path(), ec);

    std::vector<Unit> units;
    for (size_t i = o.slice; i < inputs.size(); i += o.slices)
        for (uint32_t v = 0; v < o.variants; ++v) units.push_back({i, v});
    DatasetSummary summary;
    summary.units = units.size();
    const size_t shards = (units.size() + o.shard_size - 1) / o.shard_size;
    DatasetProgress prog;
    prog.total = units.size();
    std::mutex mutex;
    std::string manifest;
    size_t written = 0;

    for (size_t shard = 0; shard < shards; ++shard) {
        const fs::path dir(out_dir);
        const std::string tokens_path = (dir / shard_name("tokens", shard, "npy")).string();
        const std::string offsets_path = (dir / shard_name("offsets", shard, "npy")).string();
        const std::string part_path = (dir / shard_name("manifest", shard, "jsonl")).string();
        const size_t first = shard * o.shard_size, last = std::min(units.size(), first + o.shard_size);
        std::string part;
        if (fs::exists(part_path) && fs::exists(tokens_path) && fs::exists(offsets_path)) {
            // The manifest part is written last: with it present the shard is complete.
            part = read_text(part_path);
            ++summary.shards_reused;
            std::istringstream lines(part);
            for (std::string line; std::getline(lines, line);) {
                const Json j = parse_stored(line, part_path, "manifest part");
                count(summary, j);
                ++prog.done;
                prog.rejected += j["status"] == "rejected";
                prog.errors += j["status"] == "error";
            }
        } else {
            // An exception from a unit or from `progress` stops every worker and is rethrown once joined.
            std::vector<Outcome> results = parallel_map<Outcome>(last - first, o.jobs, [&](size_t i) {
                const Unit& unit = units[first + i];
                Outcome r = process(inputs[unit.input], unit.variant, o, vocab);
                std::lock_guard<std::mutex> lock(mutex);  // progress as units finish, in any order
                ++prog.done;
                prog.rejected += r.line["status"] == "rejected";
                prog.errors += r.line["status"] == "error";
                prog.seconds = elapsed();
                if (progress) progress(prog);
                return r;
            });

            std::vector<uint16_t> tokens;
            std::vector<uint64_t> offsets{0};
            for (Outcome& r : results) {
                if (r.ok) {
                    r.line["shard"] = shard;
                    r.line["index"] = offsets.size() - 1;
                    tokens.insert(tokens.end(), r.tokens.begin(), r.tokens.end());
                    offsets.push_back(tokens.size());
                } else {
                    r.line["shard"] = nullptr;
                    r.line["index"] = nullptr;
                }
                count(summary, r.line);
                part += json_line(r.line);
            }
            write_file_atomically(tokens_path, npy_bytes_u16(tokens));
            write_file_atomically(offsets_path, npy_bytes_u64(offsets));
            write_file_atomically(part_path, part);
            ++written;
        }
        manifest += part;
        ++summary.shards;
        if (o.stop_after_shards && written >= o.stop_after_shards && shard + 1 < shards) {
            summary.interrupted = true;
            summary.seconds = elapsed();
            return summary;
        }
    }

    summary.seconds = elapsed();
    const fs::path dir(out_dir);
    write_file_atomically((dir / "manifest.jsonl").string(), manifest);
    write_file_atomically((dir / "vocab.json").string(), Json::parse(vocab.to_json()).dump(2) + "\n");
    Json s;
    s["format"] = "pmtok.dataset.summary";
    s["units"] = summary.units;
    s["status"] = summary.status;
    s["reasons"] = summary.reasons;
    s["shards"] = summary.shards;
    s["sequences"] = summary.sequences;
    s["tokens"] = summary.tokens;
    s["faces"] = summary.faces;
    s["truncated"] = summary.truncated;
    s["compression"] = summary.faces ? double(summary.tokens) / (9.0 * double(summary.faces)) : 0.0;
    // The only part that differs between identical runs.
    s["timing"] = {{"seconds", summary.seconds},
                   {"units_per_second", summary.seconds > 0 ? double(summary.units) / summary.seconds : 0.0},
                   {"shards_reused", summary.shards_reused}};
    write_file_atomically((dir / "summary.json").string(), s.dump(2) + "\n");
    return summary;
}

}  // namespace pmtok
