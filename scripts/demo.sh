#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the main job on the bundled sample; outputs go to out/.
# Until the whole pipeline exists, this runs the stages that do (see README, "Status").
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/apps/pavetwin tables --out out/paper
./build/apps/pavetwin simulate data/scenes/drop_box.yaml --out out/drop_box
echo "demo: outputs in out/"
