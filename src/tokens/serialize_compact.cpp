// The compact scheme's encoder: replays the splits on the mesh the decoder will hold, so every
// reference (vertex number, ring index, offset) is what the decoder resolves it to.
#include <algorithm>

#include "pmtok/error.hpp"
#include "pmtok/tokens.hpp"
#include "tokens/base_tokens.hpp"
#include "tokens/compact_layout.hpp"
#include "tokens/compact_order.hpp"  // numbered_as_read
#include "util/huge_pages.hpp"

namespace pmtok {

namespace {

[[noreturn]] void bad_split(size_t i, SplitError e) {
    throw Error(ErrorKind::invalid_argument, "split " + std::to_string(i) + " does not apply: " + to_string(e));
}

}  // namespace

std::vector<Token> serialize_compact(const ProgressiveMesh& pm, const Vocabulary& vocab, size_t max_tokens,
                                     SequenceStats* stats) {
    SequenceStats st;
    st.scheme = vocab.scheme;
    st.base_faces = pm.base.faces.size();
    st.faces = st.base_faces;
    for (const VSplit& v : pm.splits) st.faces += v.faces_added();

    const QuantizedMesh canonical = canonical_base(pm.base);
    std::vector<Token> out;
    reserve_huge(out, 3 + 9 * st.base_faces + 5 * pm.splits.size());
    append_base(out, vocab, canonical);
    if (max_tokens && out.size() + 1 > max_tokens)
        throw Error(ErrorKind::too_long, "the base mesh needs " + std::to_string(out.size() + 1) +
                                             " tokens, more than max_tokens = " + std::to_string(max_tokens));
    ReplayMesh mesh(compact::numbered_as_read(canonical));
    mesh.reserve(mesh.positions().size() + pm.splits.size(), mesh.faces().size() + 2 * pm.splits.size());
    std::vector<uint32_t> ring;
    std::vector<Token> split;
    const bool skips = compact::writes_skips(vocab);
    uint32_t previous = compact::kNoPrevious;
    for (size_t i = 0; i < pm.splits.size(); ++i) {
        const VSplit& v = pm.splits[i];
        const SplitError e = mesh.check(v);
        if (e != SplitError::none) bad_split(i, e);
        const uint32_t s = mesh.find(v.s), l = v.has_l ? mesh.find(v.l) : kNoIndex,
                       r = v.has_r ? mesh.find(v.r) : kNoIndex;
        bool boundary = false;
        compact::canonical_ring(mesh, s, ring, boundary);
        auto place = [&](uint32_t x) {  // <nil> is the place after the ring
            return x == kNoIndex ? ring.size() : size_t(std::find(ring.begin(), ring.end(), x) - ring.begin());
        };
        split.clear();
        const uint64_t skip = skips ? compact::skip_of(previous, s, mesh.positions().size()) : s,
                       pair = compact::pair_number(vocab, ring.size(), boundary, place(l), place(r));
        if (compact::is_joint_pair(vocab, skip, pair)) {
            split.push_back(compact::joint_token(vocab, skip, pair));
        } else {
            compact::append_number(split, vocab, skip);
            compact::append_number(split, vocab, pair);
        }
        const GridPoint a = compact::anchor(v.s, v.has_l ? &v.l : nullptr, v.has_r ? &v.r : nullptr);
        const compact::GridOffset d{int32_t(v.t[0]) - a[0], int32_t(v.t[1]) - a[1], int32_t(v.t[2]) - a[2]};
        const int64_t delta = compact::delta_index(vocab, d);
        const compact::GridOffset c = compact::coarse_block(vocab, d);
        const int64_t coarse = compact::coarse_index(vocab, c);
        const int32_t side = int32_t(2 * vocab.delta_radius + 1);
        if (delta >= 0) {
            split.push_back(Token(vocab.delta_offset + delta));
        } else if (coarse >= 0) {
            split.push_back(Token(vocab.coarse_offset + coarse));
            const compact::GridOffset f{d[0] - side * c[0], d[1] - side * c[1], d[2] - side * c[2]};
            split.push_back(Token(vocab.delta_offset + compact::delta_index(vocab, f)));
        } else {
            append_point(split, vocab, v.t);
        }
        if (max_tokens && out.size() + split.size() + 1 > max_tokens) break;
        out.insert(out.end(), split.begin(), split.end());
        mesh.apply(s, l, r, v.t);
        previous = s;
        ++st.vsplits;
        st.boundary_vsplits += v.is_boundary();
        st.escapes += delta < 0 && coarse < 0;
    }
    out.push_back(vocab.eos);
    st.dropped_vsplits = pm.splits.size() - st.vsplits;
    st.tokens = out.size();
    if (stats) *stats = st;
    return out;
}

}  // namespace pmtok
