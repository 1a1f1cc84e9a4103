#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>

#include "pmtok/error.hpp"
#include "pmtok/prepare.hpp"
#include "pmtok/tokens.hpp"
#include "util/json_depth.hpp"

namespace pmtok {

Vocabulary Vocabulary::reference(uint32_t bins) {
    Vocabulary v;
    v.bins = bins;
    v.validate();
    return v;
}

Vocabulary Vocabulary::coordinates_first(uint32_t bins) {
    Vocabulary v;
    v.bins = bins;
    v.coord_offset = 0;
    v.pad = Token(bins), v.bos = Token(bins + 1), v.eos = Token(bins + 2), v.sep = Token(bins + 3), v.nil = Token(bins + 4);
    v.validate();
    return v;
}

size_t Vocabulary::size() const {
    return std::max<size_t>({size_t(coord_offset) + bins, size_t(pad) + 1, size_t(bos) + 1, size_t(eos) + 1,
                             size_t(sep) + 1, size_t(nil) + 1});
}

void Vocabulary::validate() const {
    if (bins < kMinBins || bins > kMaxBins)
        throw Error(ErrorKind::invalid_argument, "vocabulary: bins " + std::to_string(bins) + " outside [" +
                                                     std::to_string(kMinBins) + ", " + std::to_string(kMaxBins) + "]");
    if (size_t(coord_offset) + bins > 65536)
        throw Error(ErrorKind::invalid_argument, "vocabulary: coordinate ids exceed 16 bits");
    const Token special[] = {pad, bos, eos, sep, nil};
    for (int i = 0; i < 5; ++i) {
        if (is_coord(special[i]))
            throw Error(ErrorKind::invalid_argument, "vocabulary: a special id falls among the coordinates");
        for (int j = 0; j < i; ++j)
            if (special[i] == special[j]) throw Error(ErrorKind::invalid_argument, "vocabulary: two special tokens share an id");
    }
}

std::string Vocabulary::to_json() const {
    nlohmann::ordered_json j;
    j["bins"] = bins;
    j["pad"] = pad, j["bos"] = bos, j["eos"] = eos, j["sep"] = sep, j["nil"] = nil;
    j["coord_offset"] = coord_offset;
    j["size"] = size();
    return j.dump();
}

Vocabulary Vocabulary::from_json(const std::string& text) {
    check_json_depth(text, "vocabulary");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw Error(ErrorKind::parse, std::string("vocabulary: ") + e.what());
    }
    Vocabulary v;
    auto field = [&](const char* name, auto& out) {
        if (!j.is_object() || !j.contains(name) || !j[name].is_number_unsigned())
            throw Error(ErrorKind::parse, std::string("vocabulary: missing or invalid '") + name + "'");
        using T = std::decay_t<decltype(out)>;
        const uint64_t x = j[name].get<uint64_t>();
        if (x > std::numeric_limits<T>::max())
            throw Error(ErrorKind::parse, std::string("vocabulary: '") + name + "' is out of range");
        out = static_cast<T>(x);
    };
    field("bins", v.bins);
    field("pad", v.pad), field("bos", v.bos), field("eos", v.eos), field("sep", v.sep), field("nil", v.nil);
    field("coord_offset", v.coord_offset);
    try {
        v.validate();
    } catch (const Error& e) {
        throw Error(ErrorKind::parse, e.what());
    }
    return v;
}

bool Vocabulary::operator==(const Vocabulary& o) const {
    return bins == o.bins && pad == o.pad && bos == o.bos && eos == o.eos && sep == o.sep && nil == o.nil &&
           coord_offset == o.coord_offset;
}

}  // namespace pmtok
