#include "util/read_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

#include "pmtok/atomic_file.hpp"
#include "pmtok/error.hpp"

namespace pmtok {
namespace {
[[noreturn]] void fail(const std::string& path, const std::string& what) {
    throw Error(ErrorKind::io, path + ": " + what);
}
}  // namespace

std::string read_file(const std::string& path) {
    if (path == "-") {
        std::string bytes((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
        if (std::cin.bad()) fail(path, "cannot read stdin");
        return bytes;
    }
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, std::string("cannot open: ") + std::strerror(errno));
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) fail(path, "read failed");
    return bytes;
}

void write_file_or_stdout(const std::string& path, const std::string& bytes) {
    if (path != "-") return write_file_atomically(path, bytes);
    std::cout.flush();
    if ((!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size()) ||
        std::fflush(stdout) != 0)
        fail("-", std::string("cannot write to stdout: ") + std::strerror(errno));
}

}  // namespace pmtok
