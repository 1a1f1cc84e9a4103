// The view page: the template with the data block and three.js filled in (assets.hpp).
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pmtok/atomic_file.hpp"
#include "pmtok/error.hpp"
#include "pmtok/progressive.hpp"
#include "pmtok/tokens.hpp"
#include "pmtok/viewer.hpp"
#include "util/byte_order.hpp"
#include "viewer/assets.hpp"

namespace pmtok {
namespace {

std::string base64(const std::string& bytes) {
    static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    for (size_t i = 0; i < bytes.size(); i += 3) {
        const size_t left = bytes.size() - i;
        uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
        if (left > 1) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
        if (left > 2) v |= uint32_t(uint8_t(bytes[i + 2]));
        out += kDigits[(v >> 18) & 63];
        out += kDigits[(v >> 12) & 63];
        out += left > 1 ? kDigits[(v >> 6) & 63] : '=';
        out += left > 2 ? kDigits[v & 63] : '=';
    }
    return out;
}

void append_point(std::string& out, const GridPoint& p, uint32_t bins) {
    for (uint16_t q : p) {
        if (q >= bins)
            throw Error(ErrorKind::invalid_argument, "view page: coordinate " + std::to_string(q) +
                                                         " is outside the grid of " + std::to_string(bins) + " bins");
        append_le(out, q);
    }
}

std::string html_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

// The data block (docs/pictures.md): JSON whose arrays are base64 of little-endian typed arrays
// (append_le). The
// library replays the chain once (LodCursor), so the page only moves the corners recorded here.
std::string data_block(const ProgressiveMesh& pm, Scheme scheme) {
    const uint32_t bins = pm.base.bins;
    std::string split_s, split_faces, split_tokens, moved_ends, moved, positions, faces;
    // Vertex numbers take 2 bytes while they fit: a third of the page for a mesh of 100k faces.
    const size_t vertices = pm.base.positions.size() + pm.splits.size();
    const uint32_t index_bytes = vertices <= 65536 ? 2 : 4;
    auto append_vertex = [&](std::string& out, uint32_t v) {
        if (index_bytes == 2) append_le(out, uint16_t(v));
        else append_le(out, v);
    };
    LodCursor cursor(pm);  // throws for a bad M0 or split before serialize() could
    uint32_t moved_count = 0;
    for (size_t i = 0; cursor.refine(); ++i) {
        const LodCursor::Step step = cursor.last_step();
        append_vertex(split_s, step.s);
        split_faces += char(pm.splits[i].faces_added());
        for (uint32_t c : step.moved_corners) append_le(moved, c);
        moved_count += uint32_t(step.moved_corners.size());
        append_le(moved_ends, moved_count);
    }
    const std::vector<size_t> tokens = level_token_counts(pm, scheme);
    for (size_t i = 0; i < pm.splits.size(); ++i) {
        const size_t added = tokens[i + 1] - tokens[i];
        if (added > 255)  // a vertexregen vsplit takes 10 or 12, a compact one fewer than 30
            throw Error(ErrorKind::invalid_argument,
                        "view page: vsplit " + std::to_string(i) + " takes " + std::to_string(added) + " tokens, over 255");
        split_tokens += char(added);
    }
    for (const GridPoint& p : cursor.positions()) append_point(positions, p, bins);
    for (const Triangle& t : cursor.faces())
        for (uint32_t v : t) append_vertex(faces, v);
    const nlohmann::ordered_json j = {{"format", "pmtok.view"},
                                      {"version", 2},
                                      {"bins", bins},
                                      {"base_vertices", pm.base.positions.size()},
                                      {"base_faces", pm.base.faces.size()},
                                      {"base_tokens", tokens[0]},
                                      {"index_bytes", index_bytes},
                                      {"positions", base64(positions)},
                                      {"faces", base64(faces)},
                                      {"split_s", base64(split_s)},
                                      {"split_faces", base64(split_faces)},
                                      {"split_tokens", base64(split_tokens)},
                                      {"moved_ends", base64(moved_ends)},
                                      {"moved", base64(moved)}};
    return j.dump();  // base64 and numbers only: nothing that could end the <script> element
}

struct Part {
    const char* placeholder;
    std::string text;
};

// The template with each placeholder, in the order they occur, replaced by its text. Inserted text is
// never searched, so three.js could hold a placeholder's spelling without harm.
std::string fill(const std::string& page, const std::vector<Part>& parts) {
    std::string out;
    size_t from = 0;
    for (const Part& p : parts) {
        const size_t at = page.find(p.placeholder, from);
        if (at == std::string::npos)
            throw Error(ErrorKind::invalid_argument, std::string("view page: the template lacks ") + p.placeholder);
        out.append(page, from, at - from);
        out += p.text;
        from = at + std::strlen(p.placeholder);
    }
    out.append(page, from, std::string::npos);
    return out;
}

}  // namespace

bool viewer_available() { return viewer::kHaveThree; }

std::string view_page_html(const ProgressiveMesh& pm, const std::string& title, Scheme scheme) {
    if (!viewer_available())
        throw Error(ErrorKind::unsupported,
                    "pmtok view: this pmtok was built without three.js (run scripts/install-deps.sh, then cmake "
                    "again and rebuild)");
    return fill(viewer::kPage, {{"@TITLE@", html_escape(title)},
                                {"@DATA@", data_block(pm, scheme)},
                                {"@THREE_CORE@", viewer::kThreeCore},
                                {"@THREE_MODULE@", viewer::kThreeModule},
                                {"@THREE_LICENSE@", viewer::kThreeLicense}});
}

void write_view_page(const std::string& path, const ProgressiveMesh& pm, const std::string& title, Scheme scheme) {
    write_file_atomically(path, view_page_html(pm, title, scheme));
}

}  // namespace pmtok
