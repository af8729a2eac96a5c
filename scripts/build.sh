#!/usr/bin/env bash
# Configures and builds pavetwin (Release) in ./build with every core. Extra arguments go to CMake's
# configure step, e.g. scripts/build.sh -DPAVETWIN_MPI=ON; PAVETWIN_TARGET=pavetwin builds
# the command alone (no test suite).
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
command -v ninja >/dev/null && [[ ! -f build/CMakeCache.txt || -f build/build.ninja ]] && generator=(-G Ninja)
cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build build -j"$(nproc)" --target "${PAVETWIN_TARGET:-all}"
