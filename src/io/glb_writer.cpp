// Writing .glb by hand: one node, one mesh, float32 positions and uint32 indices. (gltf.cpp reads.)
#include <cmath>
#include <string>

#include "io/formats.hpp"

namespace pmtok::io {

std::string encode_glb(const Mesh& mesh) {
    const size_t nv = mesh.positions.size(), nf = mesh.faces.size();
    std::string bin;
    std::string json = "{\"asset\":{\"version\":\"2.0\",\"generator\":\"pmtok\"},\"scene\":0,";
    if (nv == 0) {
        json += "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{}]}";
    } else {
        bin.reserve(nv * 12 + nf * 12);
        double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
        bool any = false;
        for (const Vec3& p : mesh.positions) {
            float f[3] = {float(p[0]), float(p[1]), float(p[2])};
            for (float x : f) append_le(bin, x);
            if (std::isfinite(f[0]) && std::isfinite(f[1]) && std::isfinite(f[2])) {
                for (int k = 0; k < 3; ++k) {
                    if (!any || f[k] < lo[k]) lo[k] = f[k];
                    if (!any || f[k] > hi[k]) hi[k] = f[k];
                }
                any = true;
            }
        }
        const size_t pos_bytes = bin.size();
        for (const Triangle& t : mesh.faces)
            for (uint32_t i : t) append_le(bin, i);
        const size_t idx_bytes = bin.size() - pos_bytes;

        json +=
            "\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],\"meshes\":[{\"primitives\":[{\"attributes\":{"
            "\"POSITION\":0}";
        // Without faces the positions are written as points (an unindexed triangle list would
        // invent faces).
        json += nf > 0 ? ",\"indices\":1,\"mode\":4}]}]," : ",\"mode\":0}]}],";
        json += "\"buffers\":[{\"byteLength\":";
        append_uint(json, bin.size());
        json += "}],\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":";
        append_uint(json, pos_bytes);
        json += ",\"target\":34962}";
        if (nf > 0) {
            json += ",{\"buffer\":0,\"byteOffset\":";
            append_uint(json, pos_bytes);
            json += ",\"byteLength\":";
            append_uint(json, idx_bytes);
            json += ",\"target\":34963}";
        }
        json += "],\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":";
        append_uint(json, nv);
        json += ",\"type\":\"VEC3\"";
        if (any) {
            json += ",\"min\":[";
            for (int k = 0; k < 3; ++k) {
                if (k) json += ',';
                append_double(json, lo[k]);
            }
            json += "],\"max\":[";
            for (int k = 0; k < 3; ++k) {
                if (k) json += ',';
                append_double(json, hi[k]);
            }
            json += "]";
        }
        json += "}";
        if (nf > 0) {
            json += ",{\"bufferView\":1,\"componentType\":5125,\"count\":";
            append_uint(json, nf * 3);
            json += ",\"type\":\"SCALAR\"}";
        }
        json += "]}";
    }
    while (json.size() % 4 != 0) json += ' ';
    while (bin.size() % 4 != 0) bin += '\0';  // already aligned: floats and uint32 only

    std::string out;
    const size_t total = 12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size());
    out.reserve(total);
    out += "glTF";
    append_le(out, uint32_t(2));
    append_le(out, uint32_t(total));
    append_le(out, uint32_t(json.size()));
    append_le(out, uint32_t(0x4E4F534A));  // "JSON"
    out += json;
    if (!bin.empty()) {
        append_le(out, uint32_t(bin.size()));
        append_le(out, uint32_t(0x004E4942));  // "BIN\0"
        out += bin;
    }
    return out;
}

}  // namespace pmtok::io
