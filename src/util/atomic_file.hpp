// Writing a whole file so that it is never seen half written.
#pragma once

#include <string>

namespace pmtok {

// A name for a temporary file next to `path`: path + ".tmp-<pid>-<n>", <n> counting calls in this
// process. When that would be longer than a file name may be (255 bytes), only a prefix of path's
// last component is kept, so a legal final name always has a legal temporary.
std::string temporary_path_for(const std::string& path);
// Whether a file name (last component) is one temporary_path_for makes: a leftover of a killed writer.
bool is_temporary_name(const std::string& filename);

// Writes `bytes` to a new temporary file next to `path` (temporary_path_for), flushes it
// to the disk (fsync), then renames it over `path`: readers, and the file system after a crash,
// see the old file or the complete new one, never a part. On failure the temporary file is removed
// and Error(io) is thrown, naming `path` and the reason.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace pmtok
