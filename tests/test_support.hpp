// Small helpers shared by the tests: temporary directories, whole-file reads and writes, the check
// that a call throws pmtok::Error of one kind with a given reason, and running the pmtok binary.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "pmtok/error.hpp"

namespace pmtok::testing {

// PMTOK_TEST_EVERY=K (CI's sanitizer stage sets 4): the heaviest tests (the dev corpus loops, the
// exhaustive mask walks) take every K-th mesh or 1/K of their steps. Memory and undefined-behaviour
// errors show on any input; the Release suite runs the full counts (K = 1, the default).
inline size_t test_every() {
    const char* k = std::getenv("PMTOK_TEST_EVERY");
    const long v = k ? std::atol(k) : 1;
    return v > 1 ? size_t(v) : 1;
}

// `call()` must throw pmtok::Error of `kind` whose message contains `reason`.
template <typename Call>
void expect_error(Call&& call, ErrorKind kind, const std::string& reason) {
    try {
        call();
        ADD_FAILURE() << "no error; expected " << reason;
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), kind) << e.what();
        EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
}

// A fresh directory under the system temp dir, removed with everything in it at scope exit.
class TempDir {
public:
    explicit TempDir(const std::string& prefix = "pmtok-test") {
        static int counter = 0;
        path_ = std::filesystem::temp_directory_path() /
                (prefix + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
        std::filesystem::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

inline std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline void spit(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
}

// ---- running the built pmtok binary (PMTOK_CLI) -------------------------------------------------
#ifdef PMTOK_CLI

inline std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

struct CliRun {
    int code = -1;
    std::string out, err;
};

// Runs a shell command in `dir`, capturing stdout and stderr.
inline CliRun run_in(const TempDir& dir, const std::string& command) {
    const std::string out = dir.file(".stdout"), err = dir.file(".stderr");
    const std::string cmd = "cd " + quote(dir.path().string()) + " && " + command + " > " + quote(out) + " 2> " +
                            quote(err) + " < /dev/null";
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return r;
}

// Runs `pmtok ARGS` (args already quoted as needed) in `dir`.
inline CliRun pmtok_run(const TempDir& dir, const std::string& args) {
    return run_in(dir, quote(PMTOK_CLI) + " " + args);
}

#endif

}  // namespace pmtok::testing
