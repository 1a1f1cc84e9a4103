// Writing .glb by hand: float32 positions and uint32 indices, one mesh per node; several meshes share
// one buffer (the levels of `pmtok lod --single`, docs/format.md "One GLB with every level").
// gltf.cpp reads.
#include <algorithm>
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "io/formats.hpp"

namespace pmtok::io {
namespace {

using Json = nlohmann::ordered_json;

// Accumulates meshes into one binary buffer and the JSON that describes them.
class GlbBuilder {
public:
    // The index of the new glTF mesh.
    size_t add_mesh(const Mesh& mesh) {
        const size_t nv = mesh.positions.size(), nf = mesh.faces.size();
        const size_t pos_offset = bin_.size();
        bool any = false;
        Json lo = Json::array({0, 0, 0}), hi = Json::array({0, 0, 0});
        float flo[3] = {0, 0, 0}, fhi[3] = {0, 0, 0};
        for (const Vec3& p : mesh.positions) {
            const float f[3] = {float(p[0]), float(p[1]), float(p[2])};
            for (float x : f) append_le(bin_, x);
            if (std::isfinite(f[0]) && std::isfinite(f[1]) && std::isfinite(f[2])) {
                for (int k = 0; k < 3; ++k) {
                    if (!any || f[k] < flo[k]) flo[k] = f[k];
                    if (!any || f[k] > fhi[k]) fhi[k] = f[k];
                }
                any = true;
            }
        }
        Json primitive = {{"attributes", {{"POSITION", accessors_.size()}}}};
        Json position = {{"bufferView", views_.size()}, {"componentType", 5126}, {"count", nv}, {"type", "VEC3"}};
        if (any) {
            for (int k = 0; k < 3; ++k) lo[k] = double(flo[k]), hi[k] = double(fhi[k]);
            position["min"] = lo;
            position["max"] = hi;
        }
        views_.push_back({{"buffer", 0}, {"byteOffset", pos_offset}, {"byteLength", nv * 12}, {"target", 34962}});
        accessors_.push_back(position);
        if (nf > 0) {
            const size_t idx_offset = bin_.size();
            for (const Triangle& t : mesh.faces)
                for (uint32_t i : t) append_le(bin_, i);
            primitive["indices"] = accessors_.size();
            views_.push_back({{"buffer", 0}, {"byteOffset", idx_offset}, {"byteLength", nf * 12}, {"target", 34963}});
            accessors_.push_back(
                {{"bufferView", views_.size() - 1}, {"componentType", 5125}, {"count", nf * 3}, {"type", "SCALAR"}});
            primitive["mode"] = 4;
        } else {
            // Without faces the positions are written as points (an unindexed triangle list would
            // invent faces).
            primitive["mode"] = 0;
        }
        meshes_.push_back({{"primitives", Json::array({primitive})}});
        return meshes_.size() - 1;
    }

    // The GLB container around `root` (asset, scenes, nodes, extensions) plus the meshes added.
    std::string finish(Json root) {
        if (!meshes_.empty()) {
            root["meshes"] = meshes_;
            root["buffers"] = Json::array({{{"byteLength", bin_.size()}}});
            root["bufferViews"] = views_;
            root["accessors"] = accessors_;
        }
        std::string json = root.dump();
        while (json.size() % 4 != 0) json += ' ';
        while (bin_.size() % 4 != 0) bin_ += '\0';  // already aligned: floats and uint32 only

        std::string out;
        const size_t total = 12 + 8 + json.size() + (bin_.empty() ? 0 : 8 + bin_.size());
        out.reserve(total);
        out += "glTF";
        append_le(out, uint32_t(2));
        append_le(out, uint32_t(total));
        append_le(out, uint32_t(json.size()));
        append_le(out, uint32_t(0x4E4F534A));  // "JSON"
        out += json;
        if (!bin_.empty()) {
            append_le(out, uint32_t(bin_.size()));
            append_le(out, uint32_t(0x004E4942));  // "BIN\0"
            out += bin_;
        }
        return out;
    }

private:
    std::string bin_;
    Json meshes_ = Json::array(), views_ = Json::array(), accessors_ = Json::array();
};

Json asset() { return {{"asset", {{"version", "2.0"}, {"generator", "pmtok"}}}, {"scene", 0}}; }

}  // namespace

std::string encode_glb(const Mesh& mesh) {
    GlbBuilder builder;
    Json root = asset();
    root["scenes"] = Json::array({{{"nodes", {0}}}});
    if (mesh.positions.empty()) {
        root["nodes"] = Json::array({Json::object()});
    } else {
        root["nodes"] = Json::array({{{"mesh", builder.add_mesh(mesh)}}});
    }
    return builder.finish(root);
}

std::string encode_lod_glb(const std::vector<LodLevel>& levels) {
    GlbBuilder builder;
    Json root = asset();
    root["scenes"] = Json::array({{{"nodes", {0}}}});
    Json nodes = Json::array(), ids = Json::array(), coverage = Json::array();
    // Node i is levels[n - 1 - i]: node 0, the finest, is the only one in the scene (viewers without
    // MSFT_lod show it) and names the coarser ones in `ids`.
    const size_t n = levels.size();
    const double finest_faces = n ? double(std::max<size_t>(1, levels.back().mesh.faces.size())) : 1;
    for (size_t i = 0; i < n; ++i) {
        const LodLevel& level = levels[n - 1 - i];
        Json node = {{"name", level.name}};
        if (!level.mesh.positions.empty()) node["mesh"] = builder.add_mesh(level.mesh);
        if (i > 0) ids.push_back(i);
        // Switch to the next coarser level once the object covers less of the screen than that
        // level's share of the finest face count (half of it): equal triangle density on screen.
        coverage.push_back(i + 1 < n ? 0.5 * double(levels[n - 2 - i].mesh.faces.size()) / finest_faces : 0.0);
        nodes.push_back(node);
    }
    if (n > 1) {
        nodes[0]["extensions"] = {{"MSFT_lod", {{"ids", ids}}}};
        nodes[0]["extras"] = {{"MSFT_screencoverage", coverage}};
        root["extensionsUsed"] = Json::array({"MSFT_lod"});
    }
    root["nodes"] = nodes;
    return builder.finish(root);
}

}  // namespace pmtok::io
