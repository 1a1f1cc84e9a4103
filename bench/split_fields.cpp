// Dumps, for every split of every accepted mesh of a corpus in the compact layout's batched order,
// the fields a layout can spell (one line each), so candidate layouts can be costed offline.
//   build/bench/pmtok_split_fields DIR > fields.tsv
// Lines: "M faces base_faces" per mesh, then per split
// "S n skip ring boundary lplace rplace dmx dmy dmz dsx dsy dsz batch_start".
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "accepted_meshes.hpp"
#include "tokens/compact_layout.hpp"
#include "tokens/compact_order.hpp"

using namespace pmtok;

int main(int argc, char** argv) {
    if (argc < 2) return 2;
    bench::for_each_accepted(argv[1], [&](const std::string&, const EncodeResult& r) {
        std::printf("M %llu %zu\n", (unsigned long long)r.stats.faces, r.progressive.base.faces.size());
        const compact::Order order = compact::batch_order(r.progressive, compact::kBatchWindowDivisor);
        ReplayMesh mesh(compact::numbered_as_read(canonical_base(r.progressive.base)));
        std::vector<uint32_t> ring;
        uint32_t prev = compact::kNoPrevious;
        for (size_t idx : order.splits) {
            const VSplit& v = r.progressive.splits[idx];
            const uint32_t s = mesh.find(v.s), l = v.has_l ? mesh.find(v.l) : ReplayMesh::kNil,
                           rr = v.has_r ? mesh.find(v.r) : ReplayMesh::kNil;
            const uint64_t n = mesh.positions().size();
            bool boundary = false;
            compact::canonical_ring(mesh, s, ring, boundary);
            auto place = [&](uint32_t x) {
                return x == ReplayMesh::kNil ? ring.size()
                                             : size_t(std::find(ring.begin(), ring.end(), x) - ring.begin());
            };
            const GridPoint a = compact::anchor(v.s, v.has_l ? &v.l : nullptr, v.has_r ? &v.r : nullptr);
            std::printf("S %llu %llu %zu %d %zu %zu %d %d %d %d %d %d %d\n", (unsigned long long)n,
                        (unsigned long long)compact::skip_of(prev, s, n), ring.size(), int(boundary), place(l),
                        place(rr), int(v.t[0]) - a[0], int(v.t[1]) - a[1], int(v.t[2]) - a[2],
                        int(v.t[0]) - v.s[0], int(v.t[1]) - v.s[1], int(v.t[2]) - v.s[2],
                        int(prev != compact::kNoPrevious && s <= prev));
            prev = s;
            mesh.apply(s, l, rr, v.t);
        }
    });
    return 0;
}
