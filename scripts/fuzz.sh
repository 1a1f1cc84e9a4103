#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) into build-fuzz/ and runs a campaign.
#
#   scripts/fuzz.sh TARGET [SECONDS [RUNS]]   TARGET: mesh_reader, encode, token_file, decoder, or all
#                                          (default 60 s each; a campaign also stops after RUNS executions)
#   scripts/fuzz.sh --list             the targets
#
# The campaign's corpus is kept in build-fuzz/corpus/TARGET (so runs accumulate), seeded from data/
# through the pmtok command: meshes in every format, token files, token streams. Findings (crash-*,
# leak-*, timeout-*) land in build-fuzz/findings/TARGET; the last lines of each run give executions
# and coverage. Environment: PMTOK_FUZZ_BUILD_DIR (default <repo>/build-fuzz).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${PMTOK_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}
TARGETS=(mesh_reader encode token_file decoder)
[ "${1:-}" = "--list" ] && { printf '%s\n' "${TARGETS[@]}"; exit 0; }
[ $# -ge 1 ] || { sed -n '2,13p' "$0"; exit 1; }
target=$1
seconds=${2:-60}
runs=${3:--1}
case " ${TARGETS[*]} all " in *" $target "*) ;; *) echo "fuzz.sh: unknown target '$target'" >&2; exit 1 ;; esac

# An existing fuzz build is reused as it is (CI's also builds the tests).
[ -f "$BUILD/CMakeCache.txt" ] || CXX=clang++ CC=clang cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DPMTOK_FUZZ=ON -DPMTOK_BUILD_TESTS=OFF -DPMTOK_BUILD_BENCH=OFF -DPMTOK_BUILD_PYTHON=OFF >/dev/null
cmake --build "$BUILD" -j "$(nproc)" --target pmtok_cli $(printf 'fuzz_%s ' "${TARGETS[@]}") >/dev/null

# Seeds: every format of the bunny's coarse levels, token files of each kind, token streams.
seeds=$BUILD/seeds
if [ ! -d "$seeds" ]; then
  tmp=$(mktemp -d)
  mkdir -p "$seeds"/{mesh_reader,encode,token_file,decoder}
  cli=$BUILD/pmtok
  i=0
  for fmt in obj ply off stl glb; do
    ASAN_OPTIONS=detect_leaks=0 "$cli" lod "$ROOT/data/bunny.obj" -o "$tmp/$fmt" --faces 8,60,400 --format $fmt >/dev/null
    for f in "$tmp/$fmt"/*; do
      case $fmt in obj) b=0 ;; ply) b=1 ;; off) b=2 ;; stl) b=3 ;; glb) b=5 ;; esac
      { printf "\\x$(printf %02x $b)"; cat "$f"; } >"$seeds/mesh_reader/$fmt-$i"
      case $fmt in obj) e=0 ;; off) e=1 ;; stl) e=2 ;; *) e= ;; esac
      [ -n "$e" ] && { printf "\\x$(printf %02x $((i % 64)))\\x$(printf %02x $e)"; cat "$f"; } >"$seeds/encode/$fmt-$i"
      i=$((i + 1))
    done
  done
  for fmt in json txt npy; do
    ASAN_OPTIONS=detect_leaks=0 "$cli" encode "$ROOT/data/bunny.obj" --max-tokens 300 -o "$seeds/token_file/bunny.$fmt"
  done
  # An icosahedron: valid at 16 bins, where the bunny is not, and it simplifies to a tetrahedron.
  { echo "v 0 1 1.618"; echo "v 0 -1 1.618"; echo "v 0 1 -1.618"; echo "v 0 -1 -1.618"
    echo "v 1 1.618 0"; echo "v -1 1.618 0"; echo "v 1 -1.618 0"; echo "v -1 -1.618 0"
    echo "v 1.618 0 1"; echo "v -1.618 0 1"; echo "v 1.618 0 -1"; echo "v -1.618 0 -1"
    for f in "1 9 2" "1 2 10" "1 10 6" "1 6 5" "1 5 9" "2 9 7" "2 7 8" "2 8 10" "9 5 11" "9 11 7" \
             "5 6 3" "5 3 11" "6 10 12" "6 12 3" "10 8 12" "4 3 12" "4 12 8" "4 8 7" "4 7 11" "4 11 3"; do
      echo "f $f"; done; } >"$tmp/ico.obj"
  ASAN_OPTIONS=detect_leaks=0 "$cli" encode "$tmp/ico.obj" --bins 16 -o "$tmp/b16.npy"
  # The decoder target reads byte 0 as bins - 2 (14: 16 bins), byte 1 as the budget, then token ids.
  /usr/bin/python3 - "$tmp/b16.npy" "$seeds/decoder" <<'PY'
import sys, numpy as np
t = np.load(sys.argv[1]).astype(np.uint8)
open(sys.argv[2] + "/bunny16", "wb").write(bytes([14, 0]) + t.tobytes())
open(sys.argv[2] + "/bunny16-budget", "wb").write(bytes([14, 2 * 150 + 1 - 256]) + t.tobytes())
PY
  rm -rf "$tmp"
fi

run() {
  local t=$1
  mkdir -p "$BUILD/corpus/$t" "$BUILD/findings/$t"
  local dict=()
  case $t in mesh_reader|encode) dict=(-dict="$ROOT/fuzz/mesh.dict") ;; esac
  echo "== fuzz_$t for ${seconds}s$([ "$runs" -ge 0 ] && echo " or $runs executions")"
  ASAN_OPTIONS=detect_leaks=1 "$BUILD/fuzz/fuzz_$t" "${dict[@]}" -max_total_time="$seconds" -runs="$runs" -rss_limit_mb=2048 \
    -timeout=20 -print_final_stats=1 \
    -artifact_prefix="$BUILD/findings/$t/" "$BUILD/corpus/$t" "$seeds/$t" 2>&1 | grep -E "^(#[0-9]+[[:space:]]+DONE|stat::|==[0-9]+==ERROR|pmtok fuzz|SUMMARY)" || true
  if ls "$BUILD/findings/$t"/* >/dev/null 2>&1; then
    echo "fuzz_$t: findings in $BUILD/findings/$t" >&2
    return 1
  fi
}

status=0
if [ "$target" = all ]; then
  for t in "${TARGETS[@]}"; do run "$t" || status=1; done
else
  run "$target" || status=1
fi
exit $status
