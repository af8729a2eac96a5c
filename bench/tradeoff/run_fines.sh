#!/usr/bin/env bash
# What the fines' mass scaling costs (issue 17): `pavetwin tradeoff` on the small gyratory scene with
# Table 5's fines kept (fines_cutoff 0 instead of 5.6 mm: the 5.6-2 mm band is then the lightest and
# sets the time step), cut to 12 gyrations, speedup.fines_mass_scale = 1 (reference), 4, 16 with
# fines_below 5.6 mm. Writes bench/results/tradeoff_fines_mass_scale.{csv,svg}.
# Usage: bash bench/tradeoff/run_fines.sh      (from the repository root, after a build; about 15 minutes)
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed -e "s/gyrate: {gyrations: 60, stop_height: 55 mm}/gyrate: {gyrations: 12}/" \
    -e "s/fraction: 0.25, fines_cutoff: 5.6 mm}/fraction: 0.25, fines_cutoff: 0 mm}/" \
    -e "s/speedup: {stiffness_scale: 0.01, density_scale: 10, time_compression: 50, materials: \[aggregate\]}/speedup: {stiffness_scale: 0.01, density_scale: 10, time_compression: 50, fines_mass_scale: 1, fines_below: 5.6 mm, materials: [aggregate]}/" \
    data/scenes/gyratory_small.yaml > "$work/gyratory_fines.yaml"
grep -q "fines_cutoff: 0 mm" "$work/gyratory_fines.yaml" && grep -q "fines_below" "$work/gyratory_fines.yaml" \
  || { echo "run_fines: gyratory_small.yaml changed; update the edits above" >&2; exit 1; }
build/apps/pavetwin -q tradeoff "$work/gyratory_fines.yaml" --vary "speedup.fines_mass_scale=1,4,16" --out "$work/out" > /dev/null
{ echo "# bench/tradeoff/run_fines.sh: gyratory_small with its fines kept, cut to 12 gyrations, 2 threads"; cat "$work/out/tradeoff.csv"; } \
  > bench/results/tradeoff_fines_mass_scale.csv
cp "$work/out/tradeoff.svg" bench/results/tradeoff_fines_mass_scale.svg
cat bench/results/tradeoff_fines_mass_scale.csv
