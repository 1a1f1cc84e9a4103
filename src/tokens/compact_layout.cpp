#include "tokens/compact_layout.hpp"

#include <algorithm>

namespace pmtok::compact {

void append_number(std::vector<Token>& out, const Vocabulary& vocab, uint64_t value) {
    Token digits[64];
    int n = 0;
    digits[n++] = Token(vocab.low_offset + value % vocab.digit_base);
    for (value /= vocab.digit_base; value > 0; value /= vocab.digit_base)
        digits[n++] = Token(vocab.high_offset + value % vocab.digit_base);
    while (n > 0) out.push_back(digits[--n]);
}

void canonical_ring(const ReplayMesh& mesh, uint32_t s, std::vector<uint32_t>& ring, bool& boundary) {
    mesh.ring(s, ring, boundary);
    if (!boundary) std::rotate(ring.begin(), std::min_element(ring.begin(), ring.end()), ring.end());
}

uint64_t pair_count(size_t ring_size, bool boundary) {
    const uint64_t m = ring_size + (boundary ? 1 : 0);
    return m * (m - 1);
}

uint64_t pair_number(size_t ring_size, bool boundary, size_t l_place, size_t r_place) {
    const uint64_t m = ring_size + (boundary ? 1 : 0);
    return uint64_t(l_place) * (m - 1) + (r_place + m - l_place) % m - 1;
}

void pair_places(size_t ring_size, bool boundary, uint64_t number, size_t& l_place, size_t& r_place) {
    const uint64_t m = ring_size + (boundary ? 1 : 0);
    l_place = size_t(number / (m - 1));
    r_place = size_t((l_place + number % (m - 1) + 1) % m);
}

namespace {
// The rank of gap g among the m - 1 gaps of m places (compact_layout.hpp), and back. With
// d = 2g - (m - 2), the distance from the middle doubled: rank d - 1 above the middle, -d at or below it.
uint64_t gap_rank(uint64_t g, uint64_t m) {
    const int64_t d = 2 * int64_t(g) - (int64_t(m) - 2);
    return uint64_t(d > 0 ? d - 1 : -d);
}
uint64_t gap_of_rank(uint64_t k, uint64_t m) {
    // d is k + 1 or -k, whichever has the parity of m - 2.
    const int64_t d = (k + 1 + m) % 2 == 0 ? int64_t(k) + 1 : -int64_t(k);
    return uint64_t((d + int64_t(m) - 2) / 2);
}
}  // namespace

uint64_t even_pair_number(size_t ring_size, bool boundary, size_t l_place, size_t r_place) {
    const uint64_t m = ring_size + (boundary ? 1 : 0);
    return gap_rank((r_place + m - l_place - 1) % m, m) * m + l_place;
}

void even_pair_places(size_t ring_size, bool boundary, uint64_t number, size_t& l_place, size_t& r_place) {
    const uint64_t m = ring_size + (boundary ? 1 : 0);
    l_place = size_t(number % m);
    r_place = size_t((l_place + gap_of_rank(number / m, m) + 1) % m);
}

GridPoint anchor(const GridPoint& s, const GridPoint* l, const GridPoint* r) {
    if (!l || !r) return s;
    GridPoint a;
    for (int i = 0; i < 3; ++i) a[i] = uint16_t((uint32_t((*l)[i]) + (*r)[i] + 1) / 2);
    return a;
}

GridOffset delta_offset(const Vocabulary& vocab, uint32_t index) {
    const int32_t side = int32_t(2 * vocab.delta_radius + 1), r = int32_t(vocab.delta_radius), i = int32_t(index);
    return {i / (side * side) - r, (i / side) % side - r, i % side - r};
}

int64_t delta_index(const Vocabulary& vocab, const GridOffset& d) {
    const int32_t side = int32_t(2 * vocab.delta_radius + 1), r = int32_t(vocab.delta_radius);
    for (int32_t c : d)
        if (c < -r || c > r) return -1;
    return ((d[0] + r) * side + (d[1] + r)) * side + (d[2] + r);
}

GridOffset coarse_block(const Vocabulary& vocab, const GridOffset& d) {
    const int32_t side = int32_t(2 * vocab.delta_radius + 1), r = int32_t(vocab.delta_radius);
    GridOffset c;
    for (int i = 0; i < 3; ++i) {
        const int32_t x = d[i] + r;  // floor division, for negative offsets too
        c[i] = x >= 0 ? x / side : -((side - 1 - x) / side);
    }
    return c;
}

int64_t coarse_index(const Vocabulary& vocab, const GridOffset& c) {
    const int32_t side = int32_t(2 * vocab.coarse_radius + 1), r = int32_t(vocab.coarse_radius);
    for (int32_t x : c)
        if (x < -r || x > r) return -1;
    const int32_t cell = ((c[0] + r) * side + (c[1] + r)) * side + (c[2] + r), centre = side * side * side / 2;
    if (cell == centre) return -1;
    return cell > centre ? cell - 1 : cell;
}

GridOffset coarse_of(const Vocabulary& vocab, uint32_t index) {
    const int32_t side = int32_t(2 * vocab.coarse_radius + 1), r = int32_t(vocab.coarse_radius);
    const int32_t centre = side * side * side / 2,
                  cell = int32_t(index) >= centre ? int32_t(index) + 1 : int32_t(index);
    return {cell / (side * side) - r, (cell / side) % side - r, cell % side - r};
}

size_t split_end(const std::vector<Token>& tokens, size_t i, const Vocabulary& vocab) {
    const size_t n = tokens.size();
    auto number = [&] {  // high* low
        while (i < n && vocab.is_high(tokens[i])) ++i;
        if (i >= n || !vocab.is_low(tokens[i])) return false;
        ++i;
        return true;
    };
    if (i < n && vocab.is_joint(tokens[i])) ++i;  // layout 3: skip and pair in one token
    else if (!number() || !number()) return 0;
    if (i >= n) return 0;
    if (vocab.is_coarse(tokens[i])) return i + 1 < n && vocab.is_delta(tokens[i + 1]) ? i + 2 : 0;  // block, offset
    if (vocab.is_delta(tokens[i])) return i + 1;
    for (int k = 0; k < 3; ++k, ++i)
        if (i >= n || !vocab.is_coord(tokens[i])) return 0;
    return i;
}

}  // namespace pmtok::compact
