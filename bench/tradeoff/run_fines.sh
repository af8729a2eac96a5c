#!/usr/bin/env bash
# What the fines' mass scaling costs (issue 17): `pavetwin tradeoff` (through run_tradeoff.sh) with
# Table 5's fines kept (fines_cutoff 0 instead of 5.6 mm: the 5.6-2 mm band is then the lightest and
# sets the time step), speedup.fines_mass_scale = 1 (reference), 4, 16 with fines_below 5.6 mm.
#   gyratory (default): the small gyratory scene cut to 12 gyrations; writes
#     bench/results/tradeoff_fines_mass_scale*.{csv,svg} (about 3 minutes a seed);
#   roller: roller_small.yaml (pour and two passes); writes bench/results/tradeoff_roller_fines_mass_scale*
#     (about 10 minutes a seed).
# SEEDS=N runs each value over N packings (the spread says how much of an error is chaos). KNOBS and
# PREFIX (run_tradeoff.sh's) vary another knob on the fines-kept scene, e.g. the time step with the
# fines setting it: KNOBS="time.step_fraction=0.2,0.3,0.5" PREFIX=roller_fines_ ... roller.
# Usage: [SEEDS=N] bash bench/tradeoff/run_fines.sh [gyratory|roller]   (from the repository root, after a build)
set -euo pipefail
cd "$(dirname "$0")/../.."
scene=${1:-gyratory}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
speedup_from="speedup: {stiffness_scale: 0.01, density_scale: 10,\(.*\) materials: \[aggregate\]}"
speedup_to="speedup: {stiffness_scale: 0.01, density_scale: 10,\1 fines_mass_scale: 1, fines_below: 5.6 mm, materials: [aggregate]}"
case $scene in
  gyratory)
    sed -e "s/gyrate: {gyrations: 60, stop_height: 55 mm}/gyrate: {gyrations: 12}/" \
        -e "s/fraction: 0.25, fines_cutoff: 5.6 mm}/fraction: 0.25, fines_cutoff: 0 mm}/" \
        -e "s/$speedup_from/$speedup_to/" data/scenes/gyratory_small.yaml > "$work/fines_kept.yaml"
    prefix= ;;
  roller)
    sed -e "s/fraction: 0.06, fines_cutoff: 5.6 mm}/fraction: 0.06, fines_cutoff: 0 mm}/" \
        -e "s/$speedup_from/$speedup_to/" data/scenes/roller_small.yaml > "$work/fines_kept.yaml"
    prefix=roller_ ;;
  *) echo "run_fines: unknown scene '$scene' (gyratory or roller)" >&2; exit 1 ;;
esac
grep -q "fines_cutoff: 0 mm" "$work/fines_kept.yaml" && grep -q "fines_below" "$work/fines_kept.yaml" \
  || { echo "run_fines: the $scene scene changed; update the edits above" >&2; exit 1; }
SCENE="$work/fines_kept.yaml" PREFIX=${PREFIX:-$prefix} KNOBS="${KNOBS:-speedup.fines_mass_scale=1,4,16}" bash bench/tradeoff/run_tradeoff.sh
