#!/usr/bin/env bash
# Installs the dependencies, builds (with the MPI domain decomposition, PAVETWIN_MPI=ON), and runs the
# default (fast) test suite, then the MPI tests on 1, 2 and 4 ranks (label mpi, one at a time: the
# ranks share the cores). Slow tests: ctest --test-dir build -L slow
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh -DPAVETWIN_MPI=ON
ctest --test-dir build -L fast --output-on-failure -j"$(nproc)"
ctest --test-dir build -L mpi --output-on-failure
