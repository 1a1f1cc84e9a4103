// The machine's dependent-load latency at several working-set sizes: the floor under the encoder's
// per-face cost at 1M faces (docs/performance.md, Scaling).
#pragma once

namespace bench {

// Registers memory_latency/<size> for 32 KiB .. 256 MiB (smoke: up to 16 MiB).
void register_memory_latency(bool smoke);

}  // namespace bench
