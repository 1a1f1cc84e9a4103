// Token files (JSON, txt, npy; detected by content) and the npy readers on arbitrary bytes: a
// TokenFile or a pmtok::Error. What parses must format and parse back to the same tokens.
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "pmtok/error.hpp"
#include "pmtok/token_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    try {
        const pmtok::TokenFile f = pmtok::parse_token_file(bytes, "fuzz", 128);
        for (pmtok::TokenFormat format : {pmtok::TokenFormat::json, pmtok::TokenFormat::txt, pmtok::TokenFormat::npy}) {
            const pmtok::TokenFile back =
                pmtok::parse_token_file(pmtok::format_token_file(f, format), "again", f.vocab.bins);
            PMTOK_FUZZ_ASSERT(back.tokens == f.tokens, "a token file did not survive formatting");
        }
    } catch (const pmtok::Error&) {
    }
    try {
        pmtok::parse_npy_u64(bytes, "fuzz");
    } catch (const pmtok::Error&) {
    }
    return 0;
}
