#!/usr/bin/env bash
# The bundled speed-ups against unscaled physics on one scene (issue 18): `pavetwin tradeoff --cases`
# on data/scenes/gyratory_reference.yaml (no speed-up: 52 GPa, real density, real time, fines kept)
# against each bundled speed-up alone and all together, over SEEDS packings (default 3):
#   stiffness: aggregate stiffness x 0.01; density: x 10 (weights kept); compression: loading 50x faster
#   (viscosities / 50); fines: the 5.6-2 mm group joins the mortar (its 68 spheres removed, the coat
#   factor of the 36 coarse ones 1.0957 -> 1.189 so the mortar volume is kept: lambda^3 = (V_coarse +
#   V_fines + V_mortar) / V_coarse with the bands' expected volumes); all: the four together (the
#   bundled scenes' settings; their step, 0.2 of critical, is the reference's).
# Writes bench/results/tradeoff_reference.{csv,svg}. About 50 minutes a seed on one core, most of it the
# reference itself. Usage: [SEEDS=N] [PAVETWIN=binary] bash bench/tradeoff/run_reference.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
seeds=${SEEDS:-3}
stiffness="speedup.stiffness_scale=0.01"
density="speedup.density_scale=10"
compression="speedup.time_compression=50"
fines="particles.groups.1.count=0,particles.groups.0.coat_factor=1.189"
"${PAVETWIN:-build/apps/pavetwin}" -q tradeoff data/scenes/gyratory_reference.yaml --seeds "$seeds" --out "$work/reference" \
  --cases "stiffness:$stiffness;density:$density;compression:$compression;fines:$fines;all:$stiffness,$density,$compression,$fines" > /dev/null
{ echo "# bench/tradeoff/run_reference.sh: gyratory_reference (unscaled) against each bundled speed-up, 1 thread, $seeds seeds a case"
  cat "$work/reference/tradeoff.csv"; } > bench/results/tradeoff_reference.csv
cp "$work/reference/tradeoff.svg" bench/results/tradeoff_reference.svg
cat bench/results/tradeoff_reference.csv
