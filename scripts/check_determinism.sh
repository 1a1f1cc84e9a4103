#!/usr/bin/env bash
# Checks that token sequences do not depend on how pmtok was compiled (docs/format.md, "Determinism").
# Builds variants of the library and CLI and compares, byte for byte, the `pmtok dataset` output of
# each with the reference build's on: the bundled meshes (data/), generated meshes full of equal
# costs (scripts/tie_meshes.py) and the dev corpus (or every K-th mesh of it) when ../shared/corpus/dev exists; at 128 and 1024
# bins, with --variants, and with both engines. One unit per shard, so each differing file names a mesh.
#
#   scripts/check_determinism.sh [--reference BUILD] [--work DIR] [--no-build] [--no-corpus] [--corpus-every K] [--skip VARIANT]...
#
# Variants, each with -DNDEBUG as Release has (CGAL checks its preconditions otherwise): O0 (the
# system compiler, -O0); and, when the CPU has FMA and clang++ exists (else skipped with a message),
# clang-fma (clang++ -O3 -march=native -ffp-contract=fast) and clang-fma-forced, the same with
# -ffp-contract=fast appended after the library's own -ffp-contract=off, which checks that the fast
# engine's arithmetic needs no flag (the cgal engine does, so it is not compared there).
# --reference: the build to compare against (default <repo>/build, holding the pmtok binary); --work:
# the variant builds and outputs (default <repo>/build-determinism); --corpus-every K: every K-th mesh
# of the dev corpus in sorted path order (default 1: all; CI uses 3, as check_aarch64.sh slices it);
# --skip VARIANT leaves a variant out (CI skips clang-fma: clang-fma-forced is the stricter clang
# build for the fast engine, and O0 compares the cgal engine).
# Exit 0 when everything matches, 1 when a sequence differs, 2 when a build or a run fails. About 13
# minutes on 2 cores with the whole corpus and no compiler cache, 8 of them the three builds.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
REF=$ROOT/build
WORK=$ROOT/build-determinism
CORPUS=${PMTOK_CORPUS_DIR:-$ROOT/../shared/corpus/dev}
build=1
every=1
skipped=" "
while [ $# -gt 0 ]; do
  case "$1" in
    --reference) REF=$2; shift ;;
    --work) WORK=$2; shift ;;
    --no-build) build=0 ;;
    --no-corpus) CORPUS="" ;;
    --corpus-every) every=$2; shift ;;
    --skip) skipped+="$2 "; shift ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
  shift
done
[ -x "$REF/pmtok" ] || { echo "no reference binary $REF/pmtok (build it first)" >&2; exit 2; }
mkdir -p "$WORK"
start=$SECONDS

# ---- variants: name, compiler, flags ---------------------------------------------------------------
variants=(O0)
declare -A cxx=([O0]=c++) flags=([O0]="-O0 -DNDEBUG") launcher=([O0]="")
if ! grep -qw fma /proc/cpuinfo; then
  echo "skip clang-fma: this CPU has no FMA, so contraction cannot change anything here"
elif ! command -v clang++ >/dev/null; then
  echo "skip clang-fma: no clang++"
else
  variants+=(clang-fma clang-fma-forced)
  cxx[clang-fma]=clang++ cxx[clang-fma-forced]=clang++
  flags[clang-fma]="-O3 -DNDEBUG -march=native -ffp-contract=fast" flags[clang-fma-forced]=${flags[clang-fma]}
  # A compiler launcher that puts the flag last, where it overrides the library's -ffp-contract=off.
  printf '#!/bin/sh\nexec "$@" -ffp-contract=fast\n' >"$WORK/contract-last.sh"
  chmod +x "$WORK/contract-last.sh"
  launcher[clang-fma]="" launcher[clang-fma-forced]=$WORK/contract-last.sh
fi
kept=()
for v in "${variants[@]}"; do
  [[ "$skipped" == *" $v "* ]] || kept+=("$v")
done
variants=("${kept[@]}")
echo "== variants: ${variants[*]}"
[ "$skipped" = " " ] || echo "== skipped:$skipped"
for v in "${variants[@]}"; do
  if [ "$build" = 1 ]; then
    echo "== build $v: ${cxx[$v]} ${flags[$v]}${launcher[$v]:+ (then -ffp-contract=fast)}"
    # Build type None: CMAKE_CXX_FLAGS alone, as a user's flags would be given.
    CXX=${cxx[$v]} cmake -S "$ROOT" -B "$WORK/$v" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="${flags[$v]}" \
      -DCMAKE_CXX_COMPILER_LAUNCHER="${launcher[$v]}" -DPMTOK_BUILD_TESTS=OFF -DPMTOK_BUILD_BENCH=OFF \
      >"$WORK/$v.log" 2>&1 && cmake --build "$WORK/$v" --target pmtok_cli -j 2 >>"$WORK/$v.log" 2>&1 ||
      { tail -30 "$WORK/$v.log"; echo "build $v failed: $WORK/$v.log" >&2; exit 2; }
  fi
  [ -x "$WORK/$v/pmtok" ] || { echo "no $WORK/$v/pmtok" >&2; exit 2; }
done
echo "== builds done after $((SECONDS - start)) s"

# ---- inputs ------------------------------------------------------------------------------------------
python3 "$ROOT/scripts/tie_meshes.py" "$WORK/ties"
small=("$ROOT/data" "$WORK/ties")
all=("${small[@]}")
if [ -n "$CORPUS" ] && [ -d "$CORPUS" ] && [ "$every" -gt 1 ]; then
  (cd "$CORPUS" && find . -name '*.obj' | LC_ALL=C sort | awk -v k="$every" 'NR % k == 1' | sed "s|^\.|$CORPUS|") >"$WORK/slice.txt"
  all+=("@$WORK/slice.txt")
  echo "corpus slice: $(wc -l <"$WORK/slice.txt") meshes (every ${every}-th of $CORPUS in sorted order)"
elif [ -n "$CORPUS" ] && [ -d "$CORPUS" ]; then
  all+=("$CORPUS")
else
  echo "skip corpus: ${CORPUS:-disabled} is absent"
fi

# ---- runs: name | options | inputs | variants left out ------------------------------------------------
# The cgal engine relies on -ffp-contract=off, so clang-fma-forced is left out of its runs; at -O0 it
# is about 20x slower, so O0 compares it on the meshes of up to 5000 faces (257 of the corpus's 300).
configs=(
  "fast-128|--bins 128|all|"
  "fast-1024|--bins 1024|all|"
  "fast-augment|--bins 128 --variants 3 --seed 7|all|"
  "cgal-128|--bins 128 --engine cgal|all|O0 clang-fma-forced"
  "cgal-128-5k|--bins 128 --engine cgal --max-faces 5000|all|clang-fma clang-fma-forced"
  "cgal-augment|--bins 1024 --engine cgal --variants 2 --seed 3|small|clang-fma-forced"
)
status=0
for c in "${configs[@]}"; do
  IFS='|' read -r name opts set skip <<<"$c"
  t0=$SECONDS
  if [ "$set" = all ]; then inputs=("${all[@]}"); else inputs=("${small[@]}"); fi
  compared=()
  for v in "${variants[@]}"; do
    [[ " $skip " == *" $v "* ]] && continue
    compared+=("$v")
  done
  [ ${#compared[@]} -gt 0 ] || { echo "$name: no variant of this run compares it"; continue; }
  for b in reference "${compared[@]}"; do
    bin=$WORK/$b/pmtok
    [ "$b" = reference ] && bin=$REF/pmtok
    out=$WORK/out/$b/$name
    rm -rf "$out"
    # shellcheck disable=SC2086
    "$bin" dataset "${inputs[@]}" -o "$out" --shard-size 1 --jobs 2 $opts >/dev/null || { echo "$b $name: pmtok dataset failed" >&2; exit 2; }
    "$ROOT/scripts/dataset_digest.sh" "$out" >"$out.sha256"
  done
  units=$(ls "$WORK/out/reference/$name"/tokens-*.npy | wc -l)
  seqs=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["sequences"])' "$WORK/out/reference/$name/summary.json")
  for v in "${compared[@]}"; do
    if cmp -s "$WORK/out/reference/$name.sha256" "$WORK/out/$v/$name.sha256"; then
      echo "$name: $v identical to reference ($units units, $seqs sequences; $((SECONDS - t0)) s for all builds)"
    else
      status=1
      echo "$name: $v DIFFERS from reference:"
      { diff "$WORK/out/reference/$name.sha256" "$WORK/out/$v/$name.sha256" || true; } | sed -n 's/^> [0-9a-f]*  tokens-\([0-9]*\)\.npy/\1/p' |
        while read -r shard; do
          echo "  $(grep -o '"input":"[^"]*","variant":[0-9]*' "$WORK/out/reference/$name/manifest-$shard.jsonl")"
        done | sort | head -20 || true
      echo "  ($(diff "$WORK/out/reference/$name.sha256" "$WORK/out/$v/$name.sha256" | grep -c '^>' || true) files differ)"
    fi
  done
done
echo "== done after $((SECONDS - start)) s"
exit $status
