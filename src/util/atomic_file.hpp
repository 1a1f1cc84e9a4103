// Writing a whole file so that it is never seen half written.
#pragma once

#include <string>

namespace pmtok {

// Writes `bytes` to a new temporary file next to `path` (named path + ".tmp-<pid>-<n>"), flushes it
// to the disk (fsync), then renames it over `path`: readers, and the file system after a crash,
// see the old file or the complete new one, never a part. On failure the temporary file is removed
// and Error(io) is thrown, naming `path` and the reason.
void write_file_atomically(const std::string& path, const std::string& bytes);

}  // namespace pmtok
