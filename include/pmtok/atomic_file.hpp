// Writing files so that they are never seen half written: under a temporary name next to the
// final one, flushed to the disk, then renamed into place. Every output pmtok writes goes this way.
#pragma once

#include <string>
#include <string_view>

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

// The same for a file written piece by piece (a report streamed while a long job runs): the
// temporary is created by the constructor, and commit() flushes and renames it. Destroyed without
// commit(), the writer removes the temporary and `path` is untouched. Every call throws Error(io)
// naming `path` on failure.
class AtomicFileWriter {
public:
    explicit AtomicFileWriter(const std::string& path);
    ~AtomicFileWriter();
    AtomicFileWriter(const AtomicFileWriter&) = delete;
    AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

    void write(std::string_view bytes);
    void commit();

private:
    [[noreturn]] void abandon(const char* what);  // closes and removes the temporary, then throws

    std::string path_, temporary_;
    int fd_ = -1;
};

}  // namespace pmtok
