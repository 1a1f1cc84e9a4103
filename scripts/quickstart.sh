#!/usr/bin/env bash
# One command for a fresh Debian 12 machine: install dependencies, build (Release) into build/, then
# run the main job on the bundled bunny: encode it to tokens, and prove the tokens decode back to
# exactly the quantized mesh at every level.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
mkdir -p out
./build/pmtok encode data/bunny.obj -o out/bunny.tokens.json
./build/pmtok decode out/bunny.tokens.json -o out/bunny.decoded.obj
./build/pmtok roundtrip data/
echo "quickstart: wrote out/bunny.tokens.json and out/bunny.decoded.obj"
