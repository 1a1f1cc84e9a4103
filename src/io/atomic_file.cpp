#include "pmtok/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>

#include "pmtok/error.hpp"

namespace pmtok {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int error) {
    throw Error(ErrorKind::io, path + ": " + what + ": " + std::strerror(error));
}

bool write_all(int fd, const char* p, size_t n) {
    while (n > 0) {
        const ssize_t w = ::write(fd, p, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            return false;
        }
        p += w;
        n -= size_t(w);
    }
    return true;
}

constexpr const char* kTemporaryMark = ".tmp-";

}  // namespace

std::string temporary_path_for(const std::string& path) {
    static std::atomic<unsigned long> counter{0};
    // Unique per process and call, so that threads and concurrent runs never share a temporary.
    const std::string suffix = kTemporaryMark + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    constexpr size_t kNameMax = 255;  // bytes per path component on Linux file systems
    const size_t slash = path.rfind('/');
    const size_t name = slash == std::string::npos ? 0 : slash + 1;
    return path.substr(0, name + std::min(path.size() - name, kNameMax - suffix.size())) + suffix;
}

bool is_temporary_name(const std::string& filename) { return filename.find(kTemporaryMark) != std::string::npos; }

AtomicFileWriter::AtomicFileWriter(const std::string& path) : path_(path) {
    for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
        temporary_ = temporary_path_for(path);
        fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);  // 0666 minus the umask
        if (fd_ < 0 && errno != EEXIST) break;
    }
    if (fd_ < 0) fail(path, "cannot create temporary file " + temporary_, errno);
}

AtomicFileWriter::~AtomicFileWriter() {
    if (fd_ < 0) return;
    ::close(fd_);
    ::unlink(temporary_.c_str());
}

void AtomicFileWriter::write(std::string_view bytes) {
    if (fd_ < 0) throw Error(ErrorKind::io, path_ + ": written after commit");
    if (!write_all(fd_, bytes.data(), bytes.size())) abandon("write error");
}

void AtomicFileWriter::commit() {
    if (fd_ < 0) throw Error(ErrorKind::io, path_ + ": committed twice");
    if (::fsync(fd_) != 0) abandon("cannot flush to disk");
    const int closed = ::close(fd_);
    fd_ = -1;
    if (closed != 0) abandon("write error");
    if (::rename(temporary_.c_str(), path_.c_str()) != 0) abandon("cannot rename the temporary file into place");
}

void AtomicFileWriter::abandon(const char* what) {
    const int e = errno;
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    ::unlink(temporary_.c_str());
    fail(path_, what, e);
}

void write_file_atomically(const std::string& path, const std::string& bytes) {
    AtomicFileWriter file(path);
    file.write(bytes);
    file.commit();
}

}  // namespace pmtok
