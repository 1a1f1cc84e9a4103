#include "decoder/split_phase.hpp"

#include "decoder/mask_bits.hpp"

namespace pmtok {

void SplitPhase::apply(uint32_t s, uint32_t l, uint32_t r, const GridPoint& t) {
    VSplit v;
    v.s = mesh_.positions()[s], v.t = t;
    v.has_l = l != ReplayMesh::kNil, v.has_r = r != ReplayMesh::kNil;
    if (v.has_l) v.l = mesh_.positions()[l];
    if (v.has_r) v.r = mesh_.positions()[r];
    mesh_.apply(s, l, r, t);
    occupancy_.add(t);
    splits_.push_back(v);
}

void SplitPhase::allow_free_x(uint64_t* mask) const {
    allow_coords(mask, vocab_);
    for (uint16_t x : occupancy_.full_xs()) forbid(mask, vocab_.coord(x));
}

void SplitPhase::allow_free_y(uint64_t* mask, uint16_t x) const {
    allow_coords(mask, vocab_);
    for (uint16_t y : occupancy_.ys(x))
        if (!occupancy_.column_has_free(x, y)) forbid(mask, vocab_.coord(y));
}

void SplitPhase::allow_free_z(uint64_t* mask, uint16_t x, uint16_t y) const {
    allow_coords(mask, vocab_);
    for (uint16_t z : occupancy_.column(x, y)) forbid(mask, vocab_.coord(z));
}

}  // namespace pmtok
