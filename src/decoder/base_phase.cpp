#include "decoder/base_phase.hpp"

#include "decoder/mask_bits.hpp"
#include "pmtok/prepare.hpp"

namespace pmtok {

void BasePhase::pending_face(GridPoint face[3]) const {
    for (int i = 0; i < 9; ++i) face[i / 3][i % 3] = pending_[i];
}

// A face the rules allow must still exist after this value.
DecodeError BasePhase::check_value(uint16_t value) const {
    GridPoint face[3];
    pending_face(face);
    switch (builder_.check(face, slot_ / 3, slot_ % 3, value)) {
        case BaseBuilder::Verdict::ok: return DecodeError::none;
        case BaseBuilder::Verdict::degenerate: return DecodeError::degenerate_face;
        case BaseBuilder::Verdict::edge_conflict: return DecodeError::base_edge_conflict;
        case BaseBuilder::Verdict::blocked: break;
    }
    return DecodeError::base_face_blocked;
}

DecodeError BasePhase::check_coord(Token t) const { return check_value(vocab_.value(t)); }

DecodeError BasePhase::check_sep() const {
    if (slot_ != 0) return DecodeError::sep_mid_face;
    if (builder_.faces().empty()) return DecodeError::empty_base;
    if (validated_faces_ != builder_.faces().size()) {  // once per face count: masks ask at every step
        validated_faces_ = builder_.faces().size();
        const QuantizedMesh m = base();
        validated_verdict_ =
            check_oriented_manifold(m) != Rejection::none ? DecodeError::invalid_base_mesh : DecodeError::none;
        if (validated_verdict_ == DecodeError::none && canonical_) {
            const QuantizedMesh c = canonical_base(m);
            size_t i = 0;
            bool same = c.faces.size() * 9 == base_coords_.size();
            for (size_t f = 0; same && f < c.faces.size(); ++f)
                for (uint32_t v : c.faces[f])
                    for (uint16_t x : c.positions[v]) same = same && base_coords_[i++] == x;
            if (!same) validated_verdict_ = DecodeError::not_canonical;
        }
    }
    return validated_verdict_;
}

void BasePhase::advance(Token coord) {
    const uint16_t value = vocab_.value(coord);
    base_coords_.push_back(value);
    pending_[slot_++] = value;
    if (slot_ == 9) {
        GridPoint face[3];
        pending_face(face);
        builder_.add_face(face);
        slot_ = 0;
    }
}

void BasePhase::allow_coords(uint64_t* mask) const {
    GridPoint face[3];
    pending_face(face);
    exceptions_.clear();
    switch (builder_.verdict_default(face, slot_ / 3, slot_ % 3, exceptions_)) {
        case BaseBuilder::Default::ok:
            pmtok::allow_coords(mask, vocab_);
            for (uint16_t q : exceptions_)
                if (check_value(q) != DecodeError::none) forbid(mask, vocab_.coord(q));
            return;
        case BaseBuilder::Default::refused:
            for (uint16_t q : exceptions_)
                if (check_value(q) == DecodeError::none) allow(mask, vocab_.coord(q));
            return;
        case BaseBuilder::Default::each:
            for (uint32_t q = 0; q < vocab_.bins; ++q)
                if (check_value(uint16_t(q)) == DecodeError::none) allow(mask, vocab_.coord(uint16_t(q)));
    }
}

}  // namespace pmtok
