#!/usr/bin/env bash
# The bundled speed-ups against unscaled physics on one scene (issue 18): `pavetwin tradeoff --cases`
# on data/scenes/gyratory_reference.yaml (no speed-up: 52 GPa, real density, real time, fines kept)
# against the bundled speed-ups alone and all together, over SEEDS packings (default 2):
#   stiffness: aggregate stiffness x 0.01; compression: loading 50x faster (viscosities / 50); all: the
#   bundled scenes' settings together: stiffness x 0.01, density x 10 (weights kept), compression 50 and
#   the 5.6-2 mm group in the mortar (its 68 spheres removed, the coat factor of the 36 coarse ones
#   1.0957 -> 1.189 so the mortar volume is kept: lambda^3 = (V_coarse + V_fines + V_mortar) / V_coarse
#   with the bands' expected volumes). Their step, 0.2 of critical, is the reference's. The density and
#   the fines alone are measured against their unscaled values on gyratory_small (run_unscaled.sh);
#   CASES="stiffness density compression fines all" runs every one here.
# Writes bench/results/tradeoff_reference.{csv,svg}. About 25 minutes a seed on one core, most of it the
# reference itself. Usage: [SEEDS=N] [CASES=...] [WORK=DIR] [PAVETWIN=binary] bash bench/tradeoff/run_reference.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
# WORK=DIR keeps the runs there: a rerun after a failure or a kill skips the runs already done.
if [[ -n ${WORK:-} ]]; then work=$WORK; mkdir -p "$work"; else work=$(mktemp -d); trap 'rm -rf "$work"' EXIT; fi
seeds=${SEEDS:-2}
stiffness="speedup.stiffness_scale=0.01"
density="speedup.density_scale=10"
compression="speedup.time_compression=50"
fines="particles.groups.1.count=0,particles.groups.0.coat_factor=1.189"
declare -A settings=([stiffness]=$stiffness [density]=$density [compression]=$compression [fines]=$fines
                     [all]="$stiffness,$density,$compression,$fines")
cases=""
for c in ${CASES:-stiffness compression all}; do cases+="${cases:+;}$c:${settings[$c]}"; done
"${PAVETWIN:-build/apps/pavetwin}" -q tradeoff data/scenes/gyratory_reference.yaml --seeds "$seeds" --out "$work/reference" --cases "$cases" > /dev/null
{ echo "# bench/tradeoff/run_reference.sh: gyratory_reference (unscaled) against ${CASES:-stiffness compression all}, 1 thread, $seeds seeds a case"
  cat "$work/reference/tradeoff.csv"; } > bench/results/tradeoff_reference.csv
cp "$work/reference/tradeoff.svg" bench/results/tradeoff_reference.svg
cat bench/results/tradeoff_reference.csv
