#!/usr/bin/env bash
# What a larger step before the bonds form costs (issue 17): `pavetwin tradeoff --cases` on a bundled
# EVCM scene as written (one step throughout: 0.2 of the critical step of the bonds) against
# `time.before_bonds.step_fraction` 0.2 and 0.5 (until bond_start, 0.5 s, the steps are that fraction
# of the critical step without the bonds: the coats' Rayleigh step, 3-6x the bonded one), over SEEDS
# packings (default 3):
#   gyratory (default): gyratory_small.yaml cut to 12 gyrations (no stop height, as run_tradeoff.sh);
#   roller: roller_small.yaml (pour and two passes).
# Writes bench/results/tradeoff_[roller_]before_bonds_seedsN.{csv,svg}. 2 threads; about 15-20 s a
# run on the 2-core machine.
# Usage: [SEEDS=N] [PAVETWIN=binary] bash bench/tradeoff/run_before_bonds.sh [gyratory|roller]
set -euo pipefail
cd "$(dirname "$0")/../.."
scene=${1:-gyratory}
case $scene in
  gyratory) file=data/scenes/gyratory_small.yaml; prefix= ;;
  roller) file=data/scenes/roller_small.yaml; prefix=roller_ ;;
  *) echo "run_before_bonds: unknown scene '$scene' (gyratory or roller)" >&2; exit 1 ;;
esac
grep -q "bond_start: 0.5 s" "$file" || { echo "run_before_bonds: $file has no bond_start; update this script" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if [[ $scene == gyratory ]]; then
  sed -e "s/gyrate: {gyrations: 60, stop_height: 55 mm}/gyrate: {gyrations: 12}/" "$file" > "$work/gyratory_12.yaml"
  grep -q "gyrations: 12}" "$work/gyratory_12.yaml" || { echo "run_before_bonds: $file changed; update the edit above" >&2; exit 1; }
  file=$work/gyratory_12.yaml
fi
seeds=${SEEDS:-3}
cases="before_bonds_0.2:time.before_bonds.step_fraction=0.2;before_bonds_0.5:time.before_bonds.step_fraction=0.5"
"${PAVETWIN:-build/apps/pavetwin}" -q tradeoff "$file" --seeds "$seeds" --out "$work/before_bonds" --cases "$cases" > /dev/null
out=bench/results/tradeoff_${prefix}before_bonds_seeds$seeds
{ echo "# bench/tradeoff/run_before_bonds.sh $scene: $(basename "$file" .yaml) as written against time.before_bonds, 2 threads, $seeds seeds a case"
  cat "$work/before_bonds/tradeoff.csv"; } > "$out.csv"
cp "$work/before_bonds/tradeoff.svg" "$out.svg"
cat "$out.csv"
