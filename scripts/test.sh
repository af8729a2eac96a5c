#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the default (fast) test suite.
# Slow tests: ctest --test-dir build -L slow
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
ctest --test-dir build -L fast --output-on-failure -j"$(nproc)"
