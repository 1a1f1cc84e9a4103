#!/usr/bin/env bash
# Builds the benchmark harness (Release, build-bench/), runs it and prints the comparison tables.
#
#   scripts/bench.sh                 full run (~5-8 min on 2 cores): every mesh incl. 1M faces, peak memory
#   scripts/bench.sh --smoke         every benchmark once, no 1M-face mesh, small memory probe (CI); exit 0
#                                    unless the build or a binary fails — no time is ever asserted
#   scripts/bench.sh --no-build      skip the build
#   scripts/bench.sh --report FILE   only print the tables of an earlier run's JSON
#   any other argument is passed to pmtok_bench (e.g. --benchmark_filter=corpus, --benchmark_repetitions=3)
#
# Environment: PMTOK_BENCH_BUILD_DIR (default <repo>/build-bench), PMTOK_BENCH_OUT (default
# <build>/bench.json; memory results go next to it as memory-*.txt).
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${PMTOK_BENCH_BUILD_DIR:-$ROOT/build-bench}
OUT=${PMTOK_BENCH_OUT:-$BUILD/bench.json}
smoke=0
build=1
report_only=""
pass=()
while [ $# -gt 0 ]; do
  case "$1" in
    --smoke) smoke=1 ;;
    --no-build) build=0 ;;
    --report) report_only="$2"; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) pass+=("$1") ;;
  esac
  shift
done

if [ -n "$report_only" ]; then
  mem=()
  for f in "$(dirname "$report_only")"/memory-*.txt; do [ -f "$f" ] && mem+=("$f"); done
  exec python3 "$ROOT/bench/report.py" "$report_only" "${mem[@]}"
fi

if [ "$build" = 1 ]; then
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DPMTOK_BUILD_BENCH=ON -DPMTOK_BUILD_TESTS=OFF >/dev/null
  cmake --build "$BUILD" --target pmtok_bench pmtok_bench_memory pmtok_python -j2
fi
BENCH="$BUILD/bench/pmtok_bench"
MEMORY="$BUILD/bench/pmtok_bench_memory"
mkdir -p "$(dirname "$OUT")"
OUTDIR=$(cd "$(dirname "$OUT")" && pwd)
rm -f "$OUTDIR"/memory-*.txt

echo "== machine: $(nproc) CPUs, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'),"\
     "$(awk '/MemTotal/ {printf "%.1f GiB", $2 / 1048576}' /proc/meminfo) RAM, load $(cut -d' ' -f1-3 /proc/loadavg)"

# Which tree was measured (read-only git query; "dirty" = uncommitted changes).
tree=$(git -C "$ROOT" describe --always --dirty 2>/dev/null || echo unknown)
pass+=("--benchmark_context=pmtok.git=$tree")

if [ "$smoke" = 1 ]; then
  "$BENCH" --smoke --benchmark_format=json --benchmark_out_format=json --benchmark_out="$OUT" "${pass[@]}" >/dev/null
  "$MEMORY" --mesh=torus100k | tee "$OUTDIR/memory-torus100k.txt"
  python3 "$ROOT/bench/report.py" "$OUT" "$OUTDIR/memory-torus100k.txt" || true
  if [ -d "$BUILD/python/pmtok" ]; then
    PYTHONPATH="$BUILD/python" /usr/bin/python3 "$ROOT/bench/python_bench.py" --quick
  fi
  exit 0
fi

start=$(date +%s)
# JSON on stdout to the file; the case log (what was prepared, merged, rejected) on stderr.
"$BENCH" --benchmark_format=json "${pass[@]}" >"$OUT"
echo "== pmtok_bench: $(( $(date +%s) - start )) s, results in $OUT"
for mesh in ico8 torus1M; do
  "$MEMORY" --mesh=$mesh >"$OUTDIR/memory-$mesh.txt"
done
echo "== total: $(( $(date +%s) - start )) s"
python3 "$ROOT/bench/report.py" "$OUT" "$OUTDIR"/memory-*.txt
if [ -d "$BUILD/python/pmtok" ]; then
  PYTHONPATH="$BUILD/python" /usr/bin/python3 "$ROOT/bench/python_bench.py"
fi
