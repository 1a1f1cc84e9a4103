// What both schemes write the same way: coordinates, and <bos> M0 <sep>.
#pragma once

#include <vector>

#include "pmtok/tokens.hpp"

namespace pmtok {

// Throws pmtok::Error(invalid_argument) when a coordinate is not below vocab.bins (its token would
// be another token's id), or pm.base.bins differs from vocab.bins (check_bins).
void check_bins(const ProgressiveMesh& pm, const Vocabulary& vocab);
void append_point(std::vector<Token>& out, const Vocabulary& vocab, const GridPoint& p);
// <bos>, the faces of `canonical` (canonical_base's output) 9 coordinates each, <sep>.
void append_base(std::vector<Token>& out, const Vocabulary& vocab, const QuantizedMesh& canonical);

// The compact scheme's serialize() (serialize_compact.cpp).
std::vector<Token> serialize_compact(const ProgressiveMesh& pm, const Vocabulary& vocab, size_t max_tokens,
                                     SequenceStats* stats);

}  // namespace pmtok
