// Format dispatch, whole-file reading, atomic writing, and the helpers shared by the format files.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>

#include "io/formats.hpp"
#include "pmtok/io.hpp"
#include "pmtok/atomic_file.hpp"
#include "util/hash.hpp"

namespace pmtok {

namespace io {

void fail(ErrorKind kind, const std::string& path, const std::string& what) { throw Error(kind, path + ": " + what); }

std::string excerpt(std::string_view token) {
    std::string s;
    const size_t limit = 32;
    for (size_t i = 0; i < token.size() && i < limit; ++i) {
        unsigned char c = static_cast<unsigned char>(token[i]);
        s += (c >= 0x20 && c < 0x7f) ? char(c) : '?';
    }
    if (token.size() > limit) s += "...";
    return s;
}

void check_face_indices(const std::string& path, const Mesh& mesh) {
    const size_t n = mesh.positions.size();
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
        for (uint32_t v : mesh.faces[f]) {
            if (v >= n) {
                parse_error(path, "face " + std::to_string(f) + " references vertex " + std::to_string(v) +
                                      " but there are only " + std::to_string(n) + " vertices");
            }
        }
    }
}

const char* parse_double_slow(const char* p, const char* end, double& out) {
    // Only reached for numbers out of double's range; strtod gives the conventional inf / 0.
    std::string copy(p, end);
    char* stop = nullptr;
    errno = 0;
    out = std::strtod(copy.c_str(), &stop);
    if (stop == copy.c_str()) return nullptr;
    return p + (stop - copy.c_str());
}

std::string_view check_text(const std::string& path, std::string_view data, const char* what) {
    if (data.size() >= 2) {
        unsigned char a = static_cast<unsigned char>(data[0]), b = static_cast<unsigned char>(data[1]);
        if ((a == 0xFE && b == 0xFF) || (a == 0xFF && b == 0xFE)) {
            parse_error(path,
                        std::string("UTF-16 encoded text is not supported (") + what + " must be ASCII or UTF-8)");
        }
    }
    const size_t probe = data.size() < 1024 ? data.size() : 1024;
    if (std::memchr(data.data(), 0, probe) != nullptr) {
        // UTF-16 without a byte order mark has a NUL in every other byte of ASCII text.
        size_t zeros = 0;
        for (size_t i = 0; i < probe; ++i) zeros += data[i] == 0;
        if (zeros * 3 >= probe) {
            parse_error(path, std::string("looks like UTF-16/UTF-32 encoded text, which is not supported (") + what +
                                  " must be ASCII or UTF-8)");
        }
        parse_error(path, std::string("contains NUL bytes: binary data, not ") + what + " text");
    }
    if (data.size() >= 3 && static_cast<unsigned char>(data[0]) == 0xEF &&
        static_cast<unsigned char>(data[1]) == 0xBB && static_cast<unsigned char>(data[2]) == 0xBF) {
        data.remove_prefix(3);
    }
    return data;
}

namespace {

std::string errno_text(int err) { return std::strerror(err); }

// The whole file in memory: mapped when large (no copy, no zero fill), otherwise one bulk read.
class FileData {
public:
    explicit FileData(const std::string& path) {
        int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) fail(ErrorKind::io, path, "cannot open: " + errno_text(errno));
        try {
            load(path, fd);
        } catch (...) {
            ::close(fd);
            throw;
        }
        ::close(fd);
    }
    ~FileData() {
        if (map_ != nullptr) ::munmap(map_, size_);
    }
    FileData(const FileData&) = delete;
    FileData& operator=(const FileData&) = delete;

    std::string_view view() const {
        return map_ != nullptr ? std::string_view(static_cast<const char*>(map_), size_)
                               : std::string_view(buf_.get(), size_);
    }

private:
    void load(const std::string& path, int fd) {
        struct stat st;
        if (::fstat(fd, &st) != 0) fail(ErrorKind::io, path, "cannot stat: " + errno_text(errno));
        if (S_ISDIR(st.st_mode)) fail(ErrorKind::io, path, "is a directory");
        constexpr size_t kMapFrom = size_t(1) << 20;
        if (S_ISREG(st.st_mode) && size_t(st.st_size) >= kMapFrom) {
            void* m = ::mmap(nullptr, size_t(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
            if (m != MAP_FAILED) {
                map_ = m;
                size_ = size_t(st.st_size);
                return;
            }
        }
        // One spare byte, so that the read reaching the end is seen without growing the buffer;
        // files of unknown size (pipes, /proc) grow it as needed.
        size_t capacity = st.st_size > 0 ? size_t(st.st_size) + 1 : 65536;
        try {
            buf_.reset(new char[capacity]);
        } catch (const std::bad_alloc&) {
            fail(ErrorKind::io, path, "file too large to read into memory");
        }
        for (;;) {
            if (size_ == capacity) {
                std::unique_ptr<char[]> bigger(new char[capacity * 2]);
                std::memcpy(bigger.get(), buf_.get(), size_);
                buf_ = std::move(bigger);
                capacity *= 2;
            }
            ssize_t n = ::read(fd, buf_.get() + size_, capacity - size_);
            if (n == 0) break;
            if (n < 0) {
                if (errno == EINTR) continue;
                fail(ErrorKind::io, path, "read error: " + errno_text(errno));
            }
            size_ += size_t(n);
        }
    }

    void* map_ = nullptr;
    std::unique_ptr<char[]> buf_;
    size_t size_ = 0;
};

}  // namespace
}  // namespace io

namespace {

struct FormatName {
    MeshFormat format;
    const char* name;
};
constexpr FormatName kFormats[] = {{MeshFormat::obj, "obj"}, {MeshFormat::ply, "ply"},   {MeshFormat::off, "off"},
                                   {MeshFormat::stl, "stl"}, {MeshFormat::gltf, "gltf"}, {MeshFormat::glb, "glb"}};

std::string extensions(bool (*keep)(MeshFormat)) {
    std::string s;
    for (const FormatName& f : kFormats)
        if (keep(f.format)) s += (s.empty() ? "." : " .") + std::string(f.name);
    return s;
}

Mesh read_bytes(const std::string& path, std::string_view data, MeshFormat format, bool in_memory, ReadReport* report) {
    if (!is_readable(format))
        io::fail(ErrorKind::unsupported, path, "unknown mesh format (expected " + readable_extensions() + ")");
    if (data.empty()) io::parse_error(path, "empty file");
    ReadReport r;
    r.format = format;
    Mesh mesh;
    try {
        switch (format) {
            case MeshFormat::obj: mesh = io::read_obj(path, data, r); break;
            case MeshFormat::ply: mesh = io::read_ply(path, data, r); break;
            case MeshFormat::off: mesh = io::read_off(path, data, r); break;
            case MeshFormat::stl: mesh = io::read_stl(path, data, r); break;
            case MeshFormat::gltf: mesh = io::read_gltf(path, data, false, in_memory, r); break;
            case MeshFormat::glb: mesh = io::read_gltf(path, data, true, in_memory, r); break;
            case MeshFormat::unknown: break;
        }
    } catch (const std::bad_alloc&) {
        io::parse_error(path, "mesh too large to hold in memory");
    } catch (const std::length_error&) {
        io::parse_error(path, "mesh too large to hold in memory");
    }
    if (report) *report = r;
    return mesh;
}

}  // namespace

MeshFormat format_from_name(const std::string& name) {
    const std::string lower = ascii::lower(std::string_view(name).substr(!name.empty() && name[0] == '.'));
    for (const FormatName& f : kFormats)
        if (lower == f.name) return f.format;
    return MeshFormat::unknown;
}

MeshFormat format_from_path(const std::string& path) {
    size_t slash = path.find_last_of('/');
    size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return MeshFormat::unknown;
    return format_from_name(path.substr(dot + 1));
}

const char* to_string(MeshFormat format) {
    for (const FormatName& f : kFormats)
        if (f.format == format) return f.name;
    return "unknown";
}

bool is_readable(MeshFormat format) { return format != MeshFormat::unknown; }
bool is_writable(MeshFormat format) { return format != MeshFormat::unknown && format != MeshFormat::gltf; }
std::string readable_extensions() { return extensions(&is_readable); }
std::string writable_extensions() { return extensions(&is_writable); }

Mesh read_mesh(const std::string& path, ReadReport* report) {
    const MeshFormat format = format_from_path(path);
    if (format == MeshFormat::unknown)
        io::fail(ErrorKind::unsupported, path, "unknown file extension (expected " + readable_extensions() + ")");
    const io::FileData file(path);
    return read_bytes(path, file.view(), format, false, report);
}

Mesh read_mesh_from_memory(std::string_view bytes, MeshFormat format, const std::string& name, ReadReport* report) {
    return read_bytes(name, bytes, format, true, report);
}

uint64_t content_hash(const std::string& path) {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) io::fail(ErrorKind::io, path, "cannot open");
    uint64_t h = kFnvOffset;
    char buf[1 << 16];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) h = fnv1a(buf, n, h);
    std::fclose(f);
    return h;
}

namespace {

// What every writer assumes: 32-bit indices that name positions.
void check_writable(const std::string& path, const Mesh& mesh) {
    const size_t n = mesh.positions.size();
    if (n > UINT32_MAX) io::fail(ErrorKind::invalid_argument, path, "too many positions to write");
    for (size_t f = 0; f < mesh.faces.size(); ++f) {
        for (uint32_t v : mesh.faces[f]) {
            if (v >= n) {
                io::fail(ErrorKind::invalid_argument, path,
                         "face " + std::to_string(f) + " references vertex " + std::to_string(v) +
                             " but the mesh has " + std::to_string(n) + " positions");
            }
        }
    }
}

}  // namespace

void write_mesh(const std::string& path, const Mesh& mesh) {
    const MeshFormat format = format_from_path(path);
    check_writable(path, mesh);
    std::string bytes;
    switch (format) {
        case MeshFormat::obj: bytes = io::encode_obj(mesh); break;
        case MeshFormat::ply: bytes = io::encode_ply(mesh); break;
        case MeshFormat::off: bytes = io::encode_off(mesh); break;
        case MeshFormat::stl: bytes = io::encode_stl(mesh); break;
        case MeshFormat::glb: bytes = io::encode_glb(mesh); break;
        case MeshFormat::gltf:
            io::fail(ErrorKind::invalid_argument, path, "writing .gltf is not supported (write .glb)");
        case MeshFormat::unknown:
            io::fail(ErrorKind::invalid_argument, path,
                     "unknown file extension for writing (expected " + writable_extensions() + ")");
    }
    write_file_atomically(path, bytes);
}

void write_lod_glb(const std::string& path, const std::vector<LodLevel>& levels) {
    if (format_from_path(path) != MeshFormat::glb)
        io::fail(ErrorKind::invalid_argument, path, "levels of detail are written to one .glb only");
    for (const LodLevel& level : levels) check_writable(path, level.mesh);
    write_file_atomically(path, io::encode_lod_glb(levels));
}

}  // namespace pmtok
