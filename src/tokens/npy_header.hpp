// The header dictionary of a NumPy .npy file, read strictly: a Python dict literal whose keys are
// strings and whose values are strings, True/False, or tuples of non-negative integers, with exactly
// the keys 'descr', 'fortran_order' and 'shape'.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pmtok {

// The first bytes of every .npy file.
constexpr std::string_view kNpyMagic("\x93NUMPY", 6);

struct NpyHeader {
    std::string descr;
    bool fortran_order = true;
    std::vector<uint64_t> shape;
};

// Throws Error(parse) "<name>: npy header: <what>" for anything else.
NpyHeader parse_npy_header(const std::string& text, const std::string& name);

}  // namespace pmtok
