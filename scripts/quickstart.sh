#!/usr/bin/env bash
# One command for a fresh Debian 12 machine: install dependencies, build (Release) into build/ (the
# library, the pmtok command and the Python module), install the Python module for Debian's
# /usr/bin/python3, then run the main job on the bundled bunny: encode it to tokens, and prove the
# tokens decode back to exactly the quantized mesh at every level, from the command line and Python.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
# PMTOK_CMAKE_ARGS adds configure options (CI: -DPMTOK_WERROR=ON).
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release ${PMTOK_CMAKE_ARGS:-}
cmake --build build -j "$(nproc)"
mkdir -p out
./build/pmtok encode data/bunny.obj -o out/bunny.tokens.json
./build/pmtok decode out/bunny.tokens.json -o out/bunny.decoded.obj
./build/pmtok roundtrip data/
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO cmake --install build --component python
/usr/bin/python3 scripts/quickstart.py data/bunny.obj out/bunny.tokens.json
echo "quickstart: wrote out/bunny.tokens.json and out/bunny.decoded.obj"
