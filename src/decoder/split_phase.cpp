#include "decoder/split_phase.hpp"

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

}  // namespace pmtok
