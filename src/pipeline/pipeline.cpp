#include "pmtok/pipeline.hpp"

#include "pmtok/decoder.hpp"
#include "pmtok/error.hpp"
#include "util/stopwatch.hpp"

namespace pmtok {
namespace {

void encode_prepared(EncodeResult& r, const EncodeOptions& options) {
    if (!r.prepared.accepted()) return;
    auto t = SteadyClock::now();
    r.progressive = simplify(r.prepared.mesh, options.engine);
    r.times.simplify = seconds_since(t);
    t = SteadyClock::now();
    r.tokens = serialize(r.progressive, Vocabulary::reference(options.bins), options.max_tokens, &r.stats);
    r.times.serialize = seconds_since(t);
}

}  // namespace

EncodeResult encode_mesh(const Mesh& mesh, const EncodeOptions& options) {
    EncodeResult r;
    const auto t = SteadyClock::now();
    PrepareOptions po(options.bins);
    po.repair = options.repair;
    po.repair_max = options.repair_max;
    po.augmentation = options.augmentation;
    r.prepared = prepare(mesh, po);
    r.times.prepare = seconds_since(t);
    encode_prepared(r, options);
    return r;
}

EncodeResult encode_file(const std::string& path, const EncodeOptions& options) {
    auto t = SteadyClock::now();
    ReadReport read;
    const Mesh mesh = read_mesh(path, &read);
    const double read_seconds = seconds_since(t);
    EncodeResult r = encode_mesh(mesh, options);
    r.read = read;
    r.times.read = read_seconds;
    return r;
}

VerifyResult verify_roundtrip(const std::vector<Token>& tokens, const Vocabulary& vocab,
                              const QuantizedMesh& expected, bool check_levels) {
    VerifyResult v;
    Decoder d(vocab);
    for (size_t i = 0; i < tokens.size(); ++i) {
        const FeedResult r = d.feed(tokens[i]);
        if (!r.ok()) {
            v.problem = "token " + std::to_string(i) + " rejected: " + to_string(r.error);
            return v;
        }
        if (check_levels && d.at_split_boundary()) {
            ++v.levels_checked;
            // M0 was validated in full at <sep>; each split changes only the stars of its vertices,
            // so checking those proves every level valid.
            if (!d.last_split_is_manifold()) {
                v.problem = "level " + std::to_string(d.splits_applied()) + " is not an oriented manifold";
                return v;
            }
        }
    }
    if (d.phase() != Decoder::Phase::done) {
        v.problem = "the sequence has no <eos>";
        return v;
    }
    if (!same_mesh(d.mesh(), expected)) {
        v.problem = "the decoded mesh differs from the expected mesh";
        return v;
    }
    v.exact = true;
    return v;
}

}  // namespace pmtok
