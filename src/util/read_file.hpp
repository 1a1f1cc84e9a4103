// Whole files in and out for the token and dataset files ("-" is stdin / stdout). Mesh files have
// their own reader (src/io), which maps large files instead of copying them.
#pragma once

#include <string>

namespace pmtok {

// The file's bytes; Error(io) "<path>: <reason>" when it is a directory or cannot be read.
std::string read_file(const std::string& path);
// write_file_atomically, or stdout for "-".
void write_file_or_stdout(const std::string& path, const std::string& bytes);

}  // namespace pmtok
