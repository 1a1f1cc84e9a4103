// Mesh bytes -> encode -> verify_roundtrip at small bins, with and without repair: every accepted
// mesh must decode back exactly, at every level. Byte 0 picks bins (2..65), repair (bit 6) and the
// compact scheme (bit 7), byte 1 the format (OBJ, OFF or binary STL, the readers most mutations
// stay inside), the rest is the file.
#include <cstdint>
#include <string_view>

#include "fuzz_support.hpp"
#include "pmtok/error.hpp"
#include "pmtok/io.hpp"
#include "pmtok/pipeline.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 2) return 0;
    static const pmtok::MeshFormat formats[] = {pmtok::MeshFormat::obj, pmtok::MeshFormat::off, pmtok::MeshFormat::stl};
    pmtok::Mesh mesh;
    try {
        mesh = pmtok::read_mesh_from_memory(std::string_view(reinterpret_cast<const char*>(data) + 2, size - 2),
                                            formats[data[1] % 3]);
    } catch (const pmtok::Error&) {
        return 0;
    }
    if (mesh.faces.size() > 4000) return 0;  // keep executions fast
    pmtok::EncodeOptions o;
    o.bins = 2 + data[0] % 64;
    o.repair = data[0] & 64;
    o.scheme = data[0] & 128 ? pmtok::Scheme::compact : pmtok::Scheme::vertexregen;
    pmtok::CheckOptions check;
    check.verify = true;
    const pmtok::CheckedEncode c = pmtok::encode_mesh_checked(mesh, o, check);
    PMTOK_FUZZ_ASSERT(c.outcome != pmtok::Outcome::mismatch, "an accepted mesh did not round-trip");
    PMTOK_FUZZ_ASSERT(c.outcome != pmtok::Outcome::error || c.reason == "invalid_argument",
                      "encoding a readable mesh failed");
    return 0;
}
