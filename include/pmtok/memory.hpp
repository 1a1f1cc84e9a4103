// The memory pmtok keeps between calls. Working arrays of 1 MiB and more (the encoder's corner
// table and heap, the decoder's mesh) are mapped on transparent huge pages, and freed ones stay
// mapped for the next call, up to 64 MiB per process: a first touch of fresh memory is dear (in a
// VM measured at 14 µs per 4 KiB page; docs/performance.md, *Process state*).
#pragma once

#include <cstddef>

namespace pmtok {

// Bytes of freed working arrays kept mapped for reuse: 0 to 64 MiB.
size_t cached_memory_bytes();

// Unmaps them, for a process that goes idle or hands its memory to others. Thread-safe, and safe at
// any time: arrays in use are not touched, and later calls map afresh.
void release_cached_memory();

}  // namespace pmtok
