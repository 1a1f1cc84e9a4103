// write_file_atomically (src/util/atomic_file.hpp): the one way pmtok writes a whole file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "pmtok/error.hpp"
#include "test_support.hpp"
#include "pmtok/atomic_file.hpp"

namespace pmtok {
namespace {

namespace fs = std::filesystem;
using testing::slurp;
using testing::TempDir;

std::vector<std::string> names_in(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

TEST(AtomicFile, WritesTheBytesAndReplacesAnOldFile) {
    TempDir dir;
    const std::string path = dir.file("out.bin");
    const std::string first("first\0with a zero", 17), second = "second";
    write_file_atomically(path, first);
    EXPECT_EQ(slurp(path), first);
    write_file_atomically(path, second);
    EXPECT_EQ(slurp(path), second);
    write_file_atomically(dir.file("empty"), "");
    EXPECT_EQ(fs::file_size(dir.file("empty")), 0u);
    EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{"empty", "out.bin"}));  // no temporaries left
}

// Throws Error(io) whose message starts with the path; nothing is left behind.
void expect_io_error(const std::string& path, const std::string& reason) {
    try {
        write_file_atomically(path, "bytes");
        FAIL() << "no error for " << path;
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::io);
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
        EXPECT_NE(what.find(reason), std::string::npos) << what;
    }
}

TEST(AtomicFile, FailuresNameThePathAndLeaveNothing) {
    TempDir dir;
    expect_io_error(dir.file("missing/out.bin"), "cannot create temporary file");
    fs::create_directories(dir.path() / "a_directory" / "inside");
    expect_io_error(dir.file("a_directory"), "cannot rename");  // a file cannot replace a directory
    EXPECT_TRUE(fs::is_directory(dir.path() / "a_directory" / "inside"));
    EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{"a_directory"}));
}

// A final name of the longest legal length still gets a legal temporary: a prefix of it is kept.
TEST(AtomicFile, ANameOfTheLongestLegalLengthCanBeWritten) {
    TempDir dir;
    for (const size_t length : {240u, 255u}) {
        const std::string name(length, 'n');
        const std::string tmp = temporary_path_for(dir.file(name));
        const std::string tmp_name = fs::path(tmp).filename().string();
        EXPECT_LE(tmp_name.size(), 255u);
        EXPECT_EQ(fs::path(tmp).parent_path(), dir.path());
        EXPECT_NE(tmp_name.find(".tmp-"), std::string::npos);  // what a dataset run clears after a crash
        write_file_atomically(dir.file(name), "long");
        EXPECT_EQ(slurp(dir.file(name)), "long");
    }
    EXPECT_EQ(names_in(dir.path()), (std::vector<std::string>{std::string(240, 'n'), std::string(255, 'n')}));
    EXPECT_NE(temporary_path_for("x"), temporary_path_for("x"));  // never one temporary for two writers
    EXPECT_EQ(temporary_path_for("x").rfind("x.tmp-", 0), 0u);    // a bare name stays in the directory
}

}  // namespace
}  // namespace pmtok
