// Shared by the fuzz targets: a finding is a crash, a sanitizer report, or a broken promise, which
// abort() turns into a crash libFuzzer records.
#pragma once

#include <cstdio>
#include <cstdlib>

#define PMTOK_FUZZ_ASSERT(cond, what)                                       \
    do {                                                                    \
        if (!(cond)) {                                                      \
            std::fprintf(stderr, "pmtok fuzz: broken promise: %s\n", what); \
            std::abort();                                                   \
        }                                                                   \
    } while (0)
