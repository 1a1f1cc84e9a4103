// Token files: round trips in json, txt and npy, the npy header layout, and malformed files.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "test_support.hpp"
#include "pmtok/error.hpp"
#include "pmtok/token_file.hpp"

namespace fs = std::filesystem;
using namespace pmtok;

namespace {

// Each test's files live in their own directory.
struct TempDir : pmtok::testing::TempDir {
    TempDir() : pmtok::testing::TempDir("pmtok-tf") {}
};
using pmtok::testing::slurp;
using pmtok::testing::spit;

TokenFile sample_file(size_t n = 200) {
    TokenFile f;
    f.vocab = Vocabulary::reference(256);
    f.source = "meshes/\"quoted\" \xc3\xa9l\xc3\xa9phant.obj";  // quotes and UTF-8 survive
    f.encoder = "pmtok 9.9.9, engine \"x\"";
    std::mt19937 rng(7);
    f.tokens.push_back(f.vocab.bos);
    for (size_t i = 0; i < n; ++i) f.tokens.push_back(Token(f.vocab.coord_offset + rng() % 256));
    f.tokens.push_back(f.vocab.eos);
    f.stats.faces = 120;
    f.stats.base_faces = 4;
    f.stats.vsplits = 13;
    f.stats.boundary_vsplits = 3;
    f.stats.dropped_vsplits = 2;
    f.stats.tokens = f.tokens.size();
    f.has_stats = true;
    return f;
}

// An npy file with the given header dictionary (padded to 64 bytes like NumPy) and raw data.
std::string make_npy(const std::string& dict, const std::string& data, int major = 1) {
    std::string header = dict;
    const size_t prefix = major == 1 ? 10 : 12;
    while ((prefix + header.size() + 1) % 64) header.push_back(' ');
    header.push_back('\n');
    std::string out("\x93NUMPY", 6);
    out.push_back(char(major));
    out.push_back(0);
    const size_t n = header.size();
    out.push_back(char(n & 0xff));
    out.push_back(char((n >> 8) & 0xff));
    if (major != 1) out.append(2, '\0');
    return out + header + data;
}

std::string u16_data(std::initializer_list<uint16_t> values) {
    std::string s;
    for (uint16_t v : values) s.push_back(char(v & 0xff)), s.push_back(char(v >> 8));
    return s;
}

// The exception kind and message of parsing `bytes`, or none.
void expect_parse_error(const std::string& bytes, const std::string& needle, ErrorKind kind = ErrorKind::parse) {
    try {
        parse_token_file(bytes, "bad.tok");
        ADD_FAILURE() << "no error; expected one mentioning '" << needle << "'";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), kind) << e.what();
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("bad.tok: ", 0), 0u) << what;  // names the file first
        EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
}

}  // namespace

TEST(TokenFile, JsonRoundTripKeepsEverything) {
    TempDir dir;
    TokenFile f = sample_file();
    f.vocab = Vocabulary::coordinates_first(300);  // a non-default layout must survive
    f.tokens = {f.vocab.bos, 0, 299, 17, f.vocab.sep, f.vocab.nil, f.vocab.eos};
    f.stats.tokens = f.tokens.size();
    const std::string path = dir.file("a.json");
    write_token_file(path, f, TokenFormat::json);
    const TokenFile g = read_token_file(path);
    EXPECT_EQ(g.tokens, f.tokens);
    EXPECT_TRUE(g.vocab == f.vocab);
    EXPECT_EQ(g.source, f.source);
    EXPECT_EQ(g.encoder, f.encoder);
    ASSERT_TRUE(g.has_stats);
    EXPECT_EQ(g.stats.faces, 120u);
    EXPECT_EQ(g.stats.base_faces, 4u);
    EXPECT_EQ(g.stats.vsplits, 13u);
    EXPECT_EQ(g.stats.boundary_vsplits, 3u);
    EXPECT_EQ(g.stats.dropped_vsplits, 2u);
    EXPECT_EQ(g.stats.tokens, f.tokens.size());
    // The documented fields are present, derived ones included.
    const std::string text = slurp(path);
    for (const char* key :
         {"\"format\": \"pmtok.tokens\"", "\"version\": 1", "\"vocabulary\"", "\"source\"", "\"encoder\"", "\"stats\"",
          "\"meshxl_ratio\"", "\"without_halfedge_tokens\"", "\"tokens\": ["})
        EXPECT_NE(text.find(key), std::string::npos) << key;
}

TEST(TokenFile, JsonWithoutStats) {
    TokenFile f = sample_file(5);
    f.has_stats = false;
    const TokenFile g = parse_token_file(format_token_file(f, TokenFormat::json), "x.json");
    EXPECT_FALSE(g.has_stats);
    EXPECT_EQ(g.tokens, f.tokens);
}

TEST(TokenFile, TxtRoundTripUsesCallerBins) {
    TempDir dir;
    const TokenFile f = sample_file(50);
    const std::string path = dir.file("a.txt");
    write_token_file(path, f, TokenFormat::txt);
    const std::string text = slurp(path);
    ASSERT_FALSE(text.empty());
    EXPECT_EQ(text.back(), '\n');
    EXPECT_EQ(text.find("  "), std::string::npos);  // single spaces
    EXPECT_EQ(text.find('\n'), text.size() - 1);    // one line
    EXPECT_EQ(text.substr(0, 2), "1 ");
    const TokenFile g = read_token_file(path, 256);
    EXPECT_EQ(g.tokens, f.tokens);
    EXPECT_TRUE(g.vocab == Vocabulary::reference(256));
    EXPECT_FALSE(g.has_stats);
    EXPECT_TRUE(read_token_file(path).vocab == Vocabulary::reference(128));  // default bins
    // Any whitespace separates ids on input.
    EXPECT_EQ(parse_token_file("\n 1\t5  6\r\n7\n2", "t.txt").tokens, (std::vector<Token>{1, 5, 6, 7, 2}));
}

TEST(TokenFile, NpyRoundTripAndHeaderLayout) {
    TempDir dir;
    // Lengths around the points where the shape's digit count changes the header length.
    for (size_t n : {0, 1, 2, 9, 10, 99, 100, 999, 1000, 12345, 100000}) {
        TokenFile f;
        f.vocab = Vocabulary::reference(128);
        for (size_t i = 0; i < n; ++i) f.tokens.push_back(Token((i * 7919) % 65536));
        const std::string path = dir.file("a" + std::to_string(n) + ".npy");
        write_token_file(path, f, TokenFormat::npy);
        const std::string bytes = slurp(path);
        ASSERT_GE(bytes.size(), 10u);
        EXPECT_EQ(bytes.substr(0, 6), std::string("\x93NUMPY", 6));
        EXPECT_EQ(bytes[6], 1);  // format 1.0
        EXPECT_EQ(bytes[7], 0);
        const size_t hlen = size_t(uint8_t(bytes[8])) | size_t(uint8_t(bytes[9])) << 8;
        EXPECT_EQ((10 + hlen) % 64, 0u) << "data must start at a multiple of 64 bytes, n = " << n;
        EXPECT_EQ(bytes.size(), 10 + hlen + 2 * n);
        const std::string header = bytes.substr(10, hlen);
        EXPECT_EQ(header.back(), '\n');
        EXPECT_EQ(header.rfind("{'descr': '<u2', 'fortran_order': False, 'shape': (" + std::to_string(n) + ",), }", 0),
                  0u)
            << header;
        // Little-endian data.
        if (n > 1) {
            EXPECT_EQ(uint8_t(bytes[10 + hlen + 2]), 7919 & 0xff);
            EXPECT_EQ(uint8_t(bytes[10 + hlen + 3]), 7919 >> 8);
        }
        const TokenFile g = read_token_file(path, 1000);
        EXPECT_EQ(g.tokens, f.tokens) << n;
        EXPECT_TRUE(g.vocab == Vocabulary::reference(1000));
        EXPECT_EQ(read_npy_u16(path), f.tokens);
    }
}

TEST(TokenFile, NpyU64) {
    TempDir dir;
    const std::vector<uint64_t> values = {0, 1, 0xffffffffffffffffull, 0x0123456789abcdefull, 1ull << 40};
    const std::string path = dir.file("offsets.npy");
    write_npy_u64(path, values);
    const std::string bytes = slurp(path);
    const size_t hlen = size_t(uint8_t(bytes[8])) | size_t(uint8_t(bytes[9])) << 8;
    EXPECT_EQ((10 + hlen) % 64, 0u);
    EXPECT_NE(bytes.find("'descr': '<u8'"), std::string::npos);
    EXPECT_EQ(bytes.size(), 10 + hlen + 8 * values.size());
    EXPECT_EQ(read_npy_u64(path), values);
    // The dtypes are not interchangeable.
    EXPECT_THROW(read_npy_u16(path), Error);
    write_npy_u16(dir.file("t.npy"), {1, 2});
    EXPECT_THROW(read_npy_u64(dir.file("t.npy")), Error);
}

TEST(TokenFile, NpyAcceptsOtherValidHeaders) {
    // Double quotes, no trailing comma in the dict, extra spaces, 16-byte alignment, format 2.0.
    const std::string data = u16_data({1, 9, 2});
    std::string dict = "{\"descr\":'<u2',  'shape':(3,),'fortran_order':False}";
    EXPECT_EQ(parse_npy_u16(make_npy(dict, data), "x.npy"), (std::vector<uint16_t>{1, 9, 2}));
    EXPECT_EQ(parse_npy_u16(make_npy(dict, data, 2), "x.npy"), (std::vector<uint16_t>{1, 9, 2}));
    std::string small("\x93NUMPY\x01\x00", 8);
    std::string h = "{'descr': '<u2', 'fortran_order': False, 'shape': (3,), }";
    while ((10 + h.size() + 1) % 16) h.push_back(' ');
    h.push_back('\n');
    small.push_back(char(h.size()));
    small.push_back(0);
    EXPECT_EQ(parse_npy_u16(small + h + data, "x.npy"), (std::vector<uint16_t>{1, 9, 2}));
}

TEST(TokenFile, DetectsFormatByContentNotName) {
    TempDir dir;
    const TokenFile f = sample_file(20);
    // Named .txt but holding JSON and npy: content wins.
    write_token_file(dir.file("a.txt"), f, TokenFormat::json);
    EXPECT_TRUE(read_token_file(dir.file("a.txt")).has_stats);
    write_token_file(dir.file("b.txt"), f, TokenFormat::npy);
    EXPECT_EQ(read_token_file(dir.file("b.txt")).tokens, f.tokens);
    EXPECT_EQ(detect_token_format("  \n{\"format\":1}"), TokenFormat::json);
    EXPECT_EQ(detect_token_format("1 2 3"), TokenFormat::txt);
    EXPECT_EQ(detect_token_format(npy_bytes_u16({1})), TokenFormat::npy);
}

TEST(TokenFile, WritesAtomicallyAndOverwrites) {
    TempDir dir;
    const std::string path = dir.file("t.json");
    spit(path, "old content");
    TokenFile f = sample_file(10);
    write_token_file(path, f, TokenFormat::json);
    EXPECT_EQ(read_token_file(path).tokens, f.tokens);
    size_t entries = 0;
    for (const auto& e : fs::directory_iterator(dir.path())) ++entries, (void)e;
    EXPECT_EQ(entries, 1u) << "no temporary file may be left behind";
    EXPECT_EQ(format_token_file(f, TokenFormat::json), slurp(path));
}

TEST(TokenFile, UnwritablePathIsAnIoError) {
    TempDir dir;
    try {
        write_token_file(dir.file("missing/sub/t.json"), sample_file(3), TokenFormat::json);
        ADD_FAILURE() << "expected an error";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::io);
        EXPECT_NE(std::string(e.what()).find("missing/sub/t.json"), std::string::npos) << e.what();
    }
    // Writing over a directory fails too and leaves nothing behind.
    fs::create_directories(dir.file("adir"));
    EXPECT_THROW(write_token_file(dir.file("adir"), sample_file(3), TokenFormat::txt), Error);
    size_t entries = 0;
    for (const auto& e : fs::directory_iterator(dir.path())) ++entries, (void)e;
    EXPECT_EQ(entries, 1u);
}

TEST(TokenFile, MissingFileIsAnIoError) {
    TempDir dir;
    try {
        read_token_file(dir.file("nope.json"));
        ADD_FAILURE() << "expected an error";
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::io);
        EXPECT_NE(std::string(e.what()).find("nope.json"), std::string::npos);
    }
}

TEST(TokenFile, OutOfVocabularyIsNotAReadError) {
    // 60000 is no token of a 128-bin vocabulary, but reporting that is the decoder's job.
    EXPECT_EQ(parse_token_file("1 60000 2\n", "t.txt").tokens, (std::vector<Token>{1, 60000, 2}));
    EXPECT_EQ(parse_token_file("1 65535 2\n", "t.txt").tokens, (std::vector<Token>{1, 65535, 2}));
    // Decimal with leading zeros is still the number it spells.
    EXPECT_EQ(parse_token_file("0001 000000065535 02\n", "t.txt").tokens, (std::vector<Token>{1, 65535, 2}));
}

TEST(TokenFile, MalformedTxt) {
    expect_parse_error("1 2 x 4", "token 2 (line 1) 'x' is not a non-negative integer");
    expect_parse_error("1 2\n3 2.5", "token 3 (line 2) '2.5'");
    expect_parse_error("1 -1 2", "'-1'");
    expect_parse_error("1 +1 2", "'+1'");
    expect_parse_error("1 65536 2", "65536 exceeds 65535");
    expect_parse_error("1 0065536 2", "0065536 exceeds 65535");
    expect_parse_error("1 99999999999999999999999 2", "exceeds 65535");
    expect_parse_error("1,2,3", "not a non-negative integer");
    expect_parse_error("[1, 2, 3]", "not a non-negative integer");
    expect_parse_error("", "no tokens");
    expect_parse_error(" \n\t", "no tokens");
}

TEST(TokenFile, MalformedJson) {
    const TokenFile f = sample_file(10);
    const std::string good = format_token_file(f, TokenFormat::json);
    auto replaced = [&](const std::string& from, const std::string& to) {
        std::string s = good;
        const size_t at = s.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return s.replace(at, from.size(), to);
    };
    expect_parse_error(good.substr(0, good.size() / 2), "malformed JSON");
    expect_parse_error("{\"tokens\": [1, 2]}", "not a token file");
    expect_parse_error(replaced("\"pmtok.tokens\"", "\"other\""), "not a token file");
    expect_parse_error(replaced("\"version\": 1", "\"version\": 4"), "unsupported token file version 4");
    expect_parse_error(replaced("\"version\": 1", "\"version\": 3"), "token file version 3 does not match its vocabulary (vertexregen)");
    // Version 2 is the compact layout 2's (tests/test_compact_layout2.cpp): refused with another vocabulary.
    expect_parse_error(replaced("\"version\": 1", "\"version\": 2"), "token file version 2 does not match its vocabulary (vertexregen)");
    expect_parse_error(replaced("\"tokens\": [1, ", "\"tokens\": [1.5, "),
                       "token 0 (1.5) is not a non-negative integer");
    expect_parse_error(replaced("\"tokens\": [1, ", "\"tokens\": [-1, "), "token 0 (-1)");
    expect_parse_error(replaced("\"tokens\": [1, ", "\"tokens\": [\"1\", "), "token 0 (\"1\")");
    expect_parse_error(replaced("\"tokens\": [1, ", "\"tokens\": [70000, "), "token 0 70000 exceeds 65535");
    expect_parse_error(replaced("\"tokens\": [", "\"tokenz\": ["), "missing 'tokens'");
    expect_parse_error(replaced("\"vocabulary\"", "\"vocab\""), "missing 'vocabulary'");
    expect_parse_error(replaced("\"bins\":256", "\"bins\":1"), "bins");
    expect_parse_error(replaced("\"base_faces\":4", "\"base_faces\":-4"), "stats.base_faces");
    expect_parse_error(replaced("\"tokens\":" + std::to_string(f.tokens.size()), "\"tokens\":3"),
                       "stats.tokens is 3 but the file has");
    expect_parse_error("[1, 2, 3]", "not a non-negative integer");  // not an object: read as txt
    // Deep enough to overflow a recursive parser's stack: refused before parsing, in the tokens and
    // in the vocabulary.
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    expect_parse_error(replaced("\"tokens\": [", "\"tokens\": [" + deep + ", "), "nested deeper than 256 levels");
    expect_parse_error(replaced("\"vocabulary\": {", "\"vocabulary\": {\"x\": " + deep + ", "),
                       "nested deeper than 256 levels");
    pmtok::testing::expect_error([&] { Vocabulary::from_json("{\"bins\": " + deep + "}"); }, ErrorKind::parse,
                                 "nested deeper than 256 levels");
}

TEST(TokenFile, MalformedNpy) {
    const std::string data = u16_data({1, 9, 2});
    const std::string ok_dict = "{'descr': '<u2', 'fortran_order': False, 'shape': (3,), }";
    ASSERT_EQ(parse_token_file(make_npy(ok_dict, data), "bad.tok").tokens, (std::vector<Token>{1, 9, 2}));

    std::string bad_magic = make_npy(ok_dict, data);
    bad_magic[5] = 'X';  // "\x93NUMPX": not npy, and not text either
    expect_parse_error(bad_magic, "bad magic");
    expect_parse_error(std::string("\x93NUMPY", 6), "truncated");
    EXPECT_THROW(parse_npy_u16("NUMPY\x01\x00", "bad.tok"), Error);
    try {
        parse_npy_u16("\x93NUMPX\x01\x00\x00\x00", "bad.tok");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("bad magic"), std::string::npos) << e.what();
    }

    std::string v9 = make_npy(ok_dict, data);
    v9[6] = 9;
    expect_parse_error(v9, "unsupported npy format version 9.0");

    for (const char* dtype : {"<u4", ">u2", "<i2", "|u1", "<f2", "u2", "<U2"})
        expect_parse_error(
            make_npy(std::string("{'descr': '") + dtype + "', 'fortran_order': False, 'shape': (3,), }", data),
            std::string("npy dtype is '") + dtype + "', expected '<u2'");
    expect_parse_error(make_npy("{'descr': '<u2', 'fortran_order': True, 'shape': (3,), }", data), "Fortran order");
    expect_parse_error(make_npy("{'descr': '<u2', 'fortran_order': False, 'shape': (1, 3), }", data), "2 dimensions");
    expect_parse_error(make_npy("{'descr': '<u2', 'fortran_order': False, 'shape': (), }", data), "0 dimensions");
    expect_parse_error(make_npy("{'descr': '<u2', 'fortran_order': False, 'shape': (3), }", data), "not a tuple");
    expect_parse_error(make_npy("{'descr': '<u2', 'fortran_order': False, 'shape': (-3,), }", data),
                       "non-negative integer");
    expect_parse_error(make_npy("{'descr': '<u2', 'fortran_order': False}", data), "missing key 'shape'");
    expect_parse_error(make_npy("{'descr': '<u2', 'shape': (3,)}", data), "missing key 'fortran_order'");
    expect_parse_error(make_npy("{'descr': '<u2', 'descr': '<u2', 'fortran_order': False, 'shape': (3,)}", data),
                       "duplicate key 'descr'");
    expect_parse_error(make_npy("{'descr': '<u2', 'fortran_order': False, 'shape': (3,), 'x': 1}", data),
                       "unexpected key 'x'");
    expect_parse_error(make_npy("{'descr': '<u2', 'fortran_order': False, 'shape': (3,), } junk", data),
                       "unexpected characters");
    expect_parse_error(make_npy("{'descr': '<u2', 'fortran_order': no, 'shape': (3,), }", data), "True or False");
    expect_parse_error(
        make_npy("{'descr': '<u2', 'fortran_order': False, 'shape': (99999999999999999999999,), }", data), "overflows");

    // Truncated data, and extra bytes after it.
    expect_parse_error(make_npy(ok_dict, data.substr(0, 5)), "npy data truncated: shape says 3 items");
    expect_parse_error(make_npy(ok_dict, data + "xy"), "2 bytes after the data");
    expect_parse_error(make_npy("{'descr': '<u2', 'fortran_order': False, 'shape': (4611686018427387904,), }", data),
                       "truncated");
    // A header length pointing past the end of the file.
    std::string cut = make_npy(ok_dict, "");
    cut.resize(40);
    expect_parse_error(cut, "npy header truncated");
    // A header that does not end in a newline.
    std::string no_nl = make_npy(ok_dict, data);
    no_nl[10 + size_t(uint8_t(no_nl[8])) - 1] = ' ';
    expect_parse_error(no_nl, "newline");
}

TEST(TokenFile, FormatNames) {
    EXPECT_EQ(token_format_from_string("npy"), TokenFormat::npy);
    EXPECT_EQ(token_format_from_string("JSON"), TokenFormat::json);
    EXPECT_THROW(token_format_from_string("csv"), Error);
    EXPECT_EQ(token_format_from_path("a/b.TXT"), TokenFormat::txt);
    EXPECT_EQ(token_format_from_path("a/b.npy"), TokenFormat::npy);
    EXPECT_EQ(token_format_from_path("a/b.tokens"), TokenFormat::json);
    EXPECT_EQ(token_format_from_path("-", TokenFormat::txt), TokenFormat::txt);
    EXPECT_STREQ(to_string(TokenFormat::txt), "txt");
}

TEST(TokenFile, BadBinsIsInvalidArgument) {
    try {
        parse_token_file("1 2", "t.txt", 1);
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::invalid_argument);
    }
    EXPECT_THROW(parse_token_file("1 2", "t.txt", 65532), Error);
}
