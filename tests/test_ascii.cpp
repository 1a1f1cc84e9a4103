// util/ascii.hpp: the one set of character classes behind every parser and option name.
#include <gtest/gtest.h>

#include "util/ascii.hpp"

namespace pmtok {
namespace {

TEST(Ascii, BlankIsWithinALineAndSpaceAddsLineEnds) {
    for (const char c : std::string(" \t\v\f")) {
        EXPECT_TRUE(ascii::is_blank(c)) << int(c);
        EXPECT_TRUE(ascii::is_space(c)) << int(c);
    }
    for (const char c : std::string("\n\r")) {
        EXPECT_FALSE(ascii::is_blank(c)) << int(c);
        EXPECT_TRUE(ascii::is_space(c)) << int(c);
    }
    for (const char c : std::string("a0_\x80\xff")) EXPECT_FALSE(ascii::is_space(c)) << int(c);
}

TEST(Ascii, LowerFoldsAsciiLettersOnly) {
    EXPECT_EQ(ascii::lower(".OBJ"), ".obj");
    EXPECT_EQ(ascii::lower("Json-NPY_09"), "json-npy_09");
    // Bytes of UTF-8 letters pass through unchanged, whatever the locale.
    EXPECT_EQ(ascii::lower("\xC3\x84X"), "\xC3\x84x");
    EXPECT_TRUE(ascii::iequals("GlB", "glb"));
    EXPECT_FALSE(ascii::iequals("glb", "glbx"));
    EXPECT_FALSE(ascii::iequals("\xC3\x84", "\xC3\xA4"));
}

TEST(Ascii, TrimRemovesSpacesAtBothEndsOnly) {
    EXPECT_EQ(ascii::trim("\t a b \r\n\v\f"), "a b");
    EXPECT_EQ(ascii::trim(" \n "), "");
    EXPECT_EQ(ascii::trim(""), "");
    EXPECT_EQ(ascii::trim("x"), "x");
}

}  // namespace
}  // namespace pmtok
