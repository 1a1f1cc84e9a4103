// Every mesh reader on arbitrary bytes: a mesh or a pmtok::Error, nothing else. The first byte
// chooses the format; the faces read must index the positions read.
#include <cstdint>
#include <string_view>

#include "fuzz_support.hpp"
#include "pmtok/error.hpp"
#include "pmtok/io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    static const pmtok::MeshFormat formats[] = {pmtok::MeshFormat::obj,  pmtok::MeshFormat::ply,
                                                pmtok::MeshFormat::off,  pmtok::MeshFormat::stl,
                                                pmtok::MeshFormat::gltf, pmtok::MeshFormat::glb};
    const pmtok::MeshFormat format = formats[data[0] % 6];
    try {
        const pmtok::Mesh m =
            pmtok::read_mesh_from_memory(std::string_view(reinterpret_cast<const char*>(data) + 1, size - 1), format);
        for (const pmtok::Triangle& f : m.faces)
            for (uint32_t v : f) PMTOK_FUZZ_ASSERT(v < m.positions.size(), "a face index outside the positions");
    } catch (const pmtok::Error&) {
    }
    return 0;
}
