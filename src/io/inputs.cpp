// Expanding the arguments of multi-mesh jobs: directories, @list files, mesh paths.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "pmtok/io.hpp"
#include "util/ascii.hpp"

namespace pmtok {
namespace {

namespace fs = std::filesystem;

void expand_one(const std::string& arg, bool allow_list, std::vector<InputPath>& out) {
    if (allow_list && arg.size() > 1 && arg[0] == '@') {
        const std::string list = arg.substr(1);
        std::ifstream in(list);
        if (!in || fs::is_directory(list)) {
            out.push_back({list, list + ": cannot read the input list"});
            return;
        }
        std::string line;
        while (std::getline(in, line)) {
            line = std::string(ascii::trim(line));
            if (line.empty() || line[0] == '#') continue;
            expand_one(line, false, out);
        }
        if (in.bad()) out.push_back({list, list + ": error while reading the input list"});
        return;
    }
    std::error_code ec;
    if (fs::is_directory(arg, ec)) {
        std::vector<std::string> found;
        fs::recursive_directory_iterator it(arg, fs::directory_options::skip_permission_denied, ec), end;
        for (; !ec && it != end; it.increment(ec)) {
            std::error_code ec2;
            if (it->is_regular_file(ec2) && is_mesh_path(it->path().string())) found.push_back(it->path().string());
        }
        if (ec) {
            out.push_back({arg, arg + ": cannot list the directory: " + ec.message()});
            return;
        }
        std::sort(found.begin(), found.end());
        for (std::string& p : found) out.push_back({std::move(p), {}});
        return;
    }
    out.push_back({arg, {}});
}

}  // namespace

std::vector<InputPath> expand_inputs(const std::vector<std::string>& args) {
    std::vector<InputPath> out;
    for (const std::string& a : args) expand_one(a, true, out);
    return out;
}

}  // namespace pmtok
