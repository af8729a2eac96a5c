#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the main job on the bundled sample: `pavetwin run`
# (data/project/sample.yaml: a phantom CT core segmented and its grains labelled, the small gyratory
# compaction, the comparison and the report out/run/report.html), then the stages the pipeline does
# not include yet: two roller passes and the bundled real CT crop. About 3 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
pt=./build/apps/pavetwin
$pt tables --out out/paper
$pt run
$pt simulate data/scenes/roller_small.yaml --out out/roller_small
$pt segment data/ct/soil_xct_10 --core none --method otsu3 --out out/segment_soil
echo "demo: open out/run/report.html; ParaView: out/run/simulate/particles.pvd, out/roller_small/particles.pvd"
