#!/usr/bin/env bash
# What the fines' mass scaling costs (issue 17): `pavetwin tradeoff` (through run_tradeoff.sh) on the
# small gyratory scene with Table 5's fines kept (fines_cutoff 0 instead of 5.6 mm: the 5.6-2 mm band
# is then the lightest and sets the time step), cut to 12 gyrations, speedup.fines_mass_scale = 1
# (reference), 4, 16 with fines_below 5.6 mm. Writes bench/results/tradeoff_fines_mass_scale*.{csv,svg};
# SEEDS=N runs each value over N packings (the spread says how much of an error is chaos).
# Usage: [SEEDS=N] bash bench/tradeoff/run_fines.sh      (from the repository root, after a build; about 3 minutes a seed)
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed -e "s/gyrate: {gyrations: 60, stop_height: 55 mm}/gyrate: {gyrations: 12}/" \
    -e "s/fraction: 0.25, fines_cutoff: 5.6 mm}/fraction: 0.25, fines_cutoff: 0 mm}/" \
    -e "s/speedup: {stiffness_scale: 0.01, density_scale: 10, time_compression: 50, materials: \[aggregate\]}/speedup: {stiffness_scale: 0.01, density_scale: 10, time_compression: 50, fines_mass_scale: 1, fines_below: 5.6 mm, materials: [aggregate]}/" \
    data/scenes/gyratory_small.yaml > "$work/gyratory_small_fines_kept.yaml"
grep -q "fines_cutoff: 0 mm" "$work/gyratory_small_fines_kept.yaml" && grep -q "fines_below" "$work/gyratory_small_fines_kept.yaml" \
  || { echo "run_fines: gyratory_small.yaml changed; update the edits above" >&2; exit 1; }
SCENE="$work/gyratory_small_fines_kept.yaml" KNOBS="speedup.fines_mass_scale=1,4,16" bash bench/tradeoff/run_tradeoff.sh
