// The view page: the template with the data block and three.js filled in (assets.hpp).
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pmtok/atomic_file.hpp"
#include "pmtok/error.hpp"
#include "pmtok/viewer.hpp"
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

// Little-endian bytes of unsigned values, as the page's typed arrays read them.
template <typename T>
void append_le(std::string& out, T v) {
    for (size_t k = 0; k < sizeof(T); ++k) out += char((v >> (8 * k)) & 0xFF);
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

// The data block (docs/pictures.md): JSON whose arrays are base64 of little-endian typed arrays.
std::string data_block(const ProgressiveMesh& pm) {
    const uint32_t bins = pm.base.bins;
    std::string positions, faces, splits, sides;
    for (const GridPoint& p : pm.base.positions) append_point(positions, p, bins);
    for (const Triangle& t : pm.base.faces)
        for (uint32_t v : t) append_le(faces, v);
    const GridPoint none{};
    for (const VSplit& s : pm.splits) {
        append_point(splits, s.s, bins);
        append_point(splits, s.has_l ? s.l : none, bins);
        append_point(splits, s.has_r ? s.r : none, bins);
        append_point(splits, s.t, bins);
        sides += char(uint8_t(s.has_l) | uint8_t(s.has_r) << 1);
    }
    const nlohmann::ordered_json j = {{"format", "pmtok.view"},
                                      {"version", 1},
                                      {"bins", bins},
                                      {"base_positions", base64(positions)},
                                      {"base_faces", base64(faces)},
                                      {"split_positions", base64(splits)},
                                      {"split_sides", base64(sides)}};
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

std::string view_page_html(const ProgressiveMesh& pm, const std::string& title) {
    if (!viewer_available())
        throw Error(ErrorKind::unsupported,
                    "pmtok view: this pmtok was built without three.js (run scripts/install-deps.sh, then cmake "
                    "again and rebuild)");
    return fill(viewer::kPage, {{"@TITLE@", html_escape(title)},
                                {"@DATA@", data_block(pm)},
                                {"@THREE_CORE@", viewer::kThreeCore},
                                {"@THREE_MODULE@", viewer::kThreeModule},
                                {"@THREE_LICENSE@", viewer::kThreeLicense}});
}

void write_view_page(const std::string& path, const ProgressiveMesh& pm, const std::string& title) {
    write_file_atomically(path, view_page_html(pm, title));
}

}  // namespace pmtok
