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
#include "pmtok/atomic_file.hpp"
#include "util/hash.hpp"
#include "util/json_depth.hpp"
#include "util/parallel_map.hpp"
#include "util/stopwatch.hpp"

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace pmtok {
namespace {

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

struct UnitResult {
    Json line;  // the manifest line, without shard and index
    std::vector<Token> tokens;
    bool ok = false;
    size_t faces = 0;
};

// One unit: the library's checked encode, and its manifest line (keys in the order of the steps
// the unit got through; the format is docs/dataset.md's).
UnitResult process(const std::string& path, uint32_t variant, const DatasetOptions& o) {
    EncodeOptions eo;
    eo.bins = o.bins;
    eo.engine = o.engine;
    eo.max_tokens = o.max_tokens;
    eo.repair = o.repair;
    eo.repair_max = o.repair_max;
    CheckOptions check;
    check.verify = o.verify;
    check.max_faces = o.max_faces;
    check.variant = variant;
    check.seed = o.seed;
    check.hash_content = true;
    CheckedEncode c = encode_file_checked(path, eo, check);

    using Stage = CheckedEncode::Stage;
    UnitResult out;
    Json& j = out.line;
    j["input"] = path;
    j["variant"] = variant;
    if (c.stage >= Stage::hashed) j["hash"] = hex(c.content_hash);
    if (c.stage >= Stage::read) j["faces_read"] = c.faces_read;
    if (c.stage >= Stage::prepared) j["repair_removed"] = c.result.prepared.report.faces_removed_by_repair;
    if (c.stage >= Stage::serialized && c.outcome != Outcome::error) {
        const SequenceStats& st = c.result.stats;
        j["faces"] = st.faces;
        j["base_faces"] = st.base_faces;
        j["vsplits"] = st.vsplits;
        j["tokens"] = st.tokens;
        j["truncated"] = st.truncated();
    }
    if (!c.ok() && c.outcome != Outcome::skipped) j["detail"] = c.detail;
    // A sequence that fails its own check is the encoder's fault: an error, not a finding.
    j["status"] = c.outcome == Outcome::mismatch ? "error" : to_string(c.outcome);
    j["reason"] = c.reason;
    if (c.ok()) {
        out.ok = true;
        out.faces = c.result.stats.faces;
        out.tokens = std::move(c.result.tokens);
    }
    return out;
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
            std::vector<UnitResult> results = parallel_map<UnitResult>(last - first, o.jobs, [&](size_t i) {
                const Unit& unit = units[first + i];
                UnitResult r = process(inputs[unit.input], unit.variant, o);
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
            for (UnitResult& r : results) {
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
