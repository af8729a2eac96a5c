#!/usr/bin/env bash
# Spheres per clump as a speed-up knob (issue 9): the same crushed grain (crushed:1) reconstructed with
# budgets of 40, 20, 10 and 5 spheres (greedy), poured as the 60 clumps of data/scenes/clump_pour.yaml
# (with its 100 free spheres) and settled, over two seeds: the DEM's wall time against the settled
# packing's centroid height, the most spheres the reference. The shape error each budget costs is in
# bench/results/reconstruct.csv. Writes bench/results/tradeoff_clump_spheres.{csv,svg}.
# Usage: bash bench/tradeoff/run_clump_spheres.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
build/apps/pavetwin -q reconstruct --shape crushed:1 --spheres 40,20,10,5 --method greedy --no-surfaces --out "$work/t" > /dev/null
values=""
for n in 40 20 10 5; do values+="${values:+,}$work/t/templates/greedy_$n.json"; done
build/apps/pavetwin -q tradeoff data/scenes/clump_pour.yaml --vary "particles.groups.0.template=$values" --seeds 2 --out "$work/run" > /dev/null
{
  echo "# bench/tradeoff/run_clump_spheres.sh: clump_pour (60 clumps of crushed:1 + 100 spheres), 2 threads, 2 seeds a value"
  grep -n "" "$work/t/quality.csv" | sed -n '2,$p' | awk -F, '{print "# greedy_" $3 ".json: " $4 " spheres used of " $3 ", Dice " $5}'
  sed "s|$work/t/templates/||g" "$work/run/tradeoff.csv"
} > bench/results/tradeoff_clump_spheres.csv
sed "s|$work/t/templates/||g" "$work/run/tradeoff.svg" > bench/results/tradeoff_clump_spheres.svg
cat bench/results/tradeoff_clump_spheres.csv
