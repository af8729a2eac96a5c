#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the main job on the bundled sample; outputs go to out/.
# Until the whole pipeline (`pavetwin run`, issue 8) exists, this runs the stages that do, in the
# pipeline's order (README, "Status"); about 3 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
pt=./build/apps/pavetwin
$pt tables --out out/paper
# The lab half: a phantom core with known voids, its void profile and grains; the real CT crop.
$pt phantom --out out/phantom --size 200 200 60 --voxel "0.5 mm" --seed 2
$pt segment out/phantom --glob "*.tif" --voxel "0.5 mm" --out out/segment_phantom
$pt grains out/phantom --glob "*.tif" --voxel "0.5 mm" --out out/grains_phantom
$pt segment data/ct/soil_xct_10 --core none --method otsu3 --out out/segment_soil
# The simulation half: the small gyratory compaction and two roller passes (EVCM, explicit speed-ups).
$pt simulate data/scenes/gyratory_small.yaml --out out/gyratory_small
$pt simulate data/scenes/roller_small.yaml --out out/roller_small
echo "demo: outputs in out/ (open out/gyratory_small/particles.pvd in ParaView; gyrations.csv, passes.csv,"
echo "      out/segment_phantom/profile.csv beside out/phantom/truth.csv)"
