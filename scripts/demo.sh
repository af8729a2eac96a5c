#!/usr/bin/env bash
# Installs the dependencies, builds, and runs the main job on the bundled sample: `pavetwin run`
# (data/project/sample.yaml: a phantom CT core segmented, its grains labelled and reconstructed as
# sphere clusters, the small gyratory compaction, the comparison and the report out/run/report.html),
# then two roller passes (their report beside the scan: out/roller_small/report.html) and the bundled real CT crop with its scan report (the profile per method,
# the band, the drift found: out/segment_soil/report.html). About 3 minutes on 2 cores after the build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
PAVETWIN_TARGET=pavetwin bash scripts/build.sh  # the command alone: the main job needs no test suite
pt=./build/apps/pavetwin
$pt tables --out out/paper
$pt run
$pt simulate data/scenes/roller_small.yaml --out out/roller_small
$pt report --lab out/run/segment --sim out/roller_small --out out/roller_small/report.html
$pt segment data/ct/soil_xct_10 --voxel "0.1 mm" --core none --method otsu3 --drift vertical --uncertainty --out out/segment_soil
$pt report --lab out/segment_soil --out out/segment_soil/report.html
echo "demo: open out/run/report.html, out/roller_small/report.html and out/segment_soil/report.html; ParaView: out/run/simulate/particles.pvd,"
echo "      out/roller_small/particles.pvd, out/run/reconstruct/clusters/*.vtp (Glyph by radius) beside out/run/reconstruct/surfaces/*.vtp"
