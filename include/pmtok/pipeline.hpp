// The whole encode job in one call, and the round-trip proof that decoding gives the input back.
//   read -> prepare (normalize, quantize, clean, validate) -> simplify -> serialize
#pragma once

#include <string>
#include <vector>

#include "pmtok/io.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/progressive.hpp"
#include "pmtok/tokens.hpp"

namespace pmtok {

struct EncodeOptions {
    uint32_t bins = 128;
    Engine engine = Engine::fast;
    size_t max_tokens = 0;  // 0: no limit
    bool repair = false;    // see PrepareOptions::repair
    double repair_max = 0.05;
    // Applied after normalization, before quantization: a data loader can tokenize augmented copies
    // on the fly with random_augmentation(seed, key, variant).
    Augmentation augmentation;
};

// Seconds spent in each stage.
struct StageTimes {
    double read = 0, prepare = 0, simplify = 0, serialize = 0;
};

struct EncodeResult {
    ReadReport read;
    Prepared prepared;  // the cleaned quantized mesh M, the cleaning report, or the rejection
    ProgressiveMesh progressive;
    std::vector<Token> tokens;
    SequenceStats stats;
    StageTimes times;
    bool accepted() const { return prepared.accepted(); }
};

// Encodes a mesh already in memory. A rejected mesh gives accepted() == false and no tokens.
// Throws pmtok::Error(too_long) when max_tokens cannot even hold M0.
EncodeResult encode_mesh(const Mesh& mesh, const EncodeOptions& options = {});
// Reads and encodes a file; throws pmtok::Error when the file cannot be read.
EncodeResult encode_file(const std::string& path, const EncodeOptions& options = {});

struct VerifyResult {
    bool exact = false;       // the last level equals `expected` exactly
    size_t levels_checked = 0;
    std::string problem;      // when not exact: what went wrong (and at which token or level)
};

// Decodes `tokens` through the Decoder state machine, checks that every level is a valid oriented
// manifold with unique positions (when check_levels) and that the finest level equals `expected`.
// With a truncated sequence, pass the mesh at the truncated level as `expected`. A sequence that does
// not decode is a result (exact false, the problem says which token); throws only
// pmtok::Error(invalid_argument) for an invalid vocabulary.
VerifyResult verify_roundtrip(const std::vector<Token>& tokens, const Vocabulary& vocab,
                              const QuantizedMesh& expected, bool check_levels = true);

}  // namespace pmtok
