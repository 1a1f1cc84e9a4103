// The M0 phase of the decoder, the same in both schemes: faces of 9 coordinate tokens up to <sep>.
#pragma once

#include <cstdint>
#include <vector>

#include "decoder/base_builder.hpp"
#include "pmtok/decoder.hpp"

namespace pmtok {

class BasePhase {
public:
    // strict: the token-budget mode (BaseBuilder's strict).
    BasePhase(const Vocabulary& vocab, bool strict, bool canonical)
        : vocab_(vocab), canonical_(canonical), builder_(vocab.bins, strict) {}

    bool at_face_start() const { return slot_ == 0; }
    // The verdict on coordinate token t (is_coord) and on <sep>.
    DecodeError check_coord(Token t) const;
    DecodeError check_sep() const;
    void advance(Token coord);
    // Sets the bits of the coordinates check_coord accepts.
    void allow_coords(uint64_t* mask) const;

    const std::vector<GridPoint>& positions() const { return builder_.positions(); }
    const std::vector<Triangle>& faces() const { return builder_.faces(); }
    // At <sep>: M0 and its occupancy; the phase is spent.
    QuantizedMesh base() const { return QuantizedMesh{vocab_.bins, builder_.positions(), builder_.faces()}; }
    GridOccupancy take_occupancy() { return builder_.take_occupancy(); }

private:
    void pending_face(GridPoint face[3]) const;  // its corners so far
    DecodeError check_value(uint16_t value) const;

    Vocabulary vocab_;
    bool canonical_;
    uint16_t pending_[9] = {};  // coordinates of the face being read
    int slot_ = 0;              // how many of them
    BaseBuilder builder_;
    mutable std::vector<uint16_t> exceptions_;  // allow_coords(): the values verdict_default() leaves to check
    std::vector<uint16_t> base_coords_;         // as received, for the canonical check
    mutable size_t validated_faces_ = size_t(-1);
    mutable DecodeError validated_verdict_ = DecodeError::none;
};

}  // namespace pmtok
