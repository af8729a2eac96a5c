#!/usr/bin/env bash
# Speed against accuracy (issue 9): `pavetwin tradeoff` on the small gyratory scene cut to 12
# gyrations (no stop height), one knob at a time, the most accurate value first:
#   time compression 25, 50, 100; stiffness scale 0.02, 0.01, 0.005; time step 0.1, 0.2, 0.3 of critical;
#   density scale 1, 10, 30. KNOBS="key=v1,v2;key2=..." runs other knobs; SEEDS=N runs each value over N
#   packings (particles.seed 1..N; the files then end in _seedsN).
# Writes bench/results/tradeoff_<knob>.{csv,svg}. Usage: bash bench/tradeoff/run_tradeoff.sh
# (values may hold spaces: KNOBS="neighbors.skin=0.5 mm,1 mm,2 mm"). SCENE=file runs another scene,
# PREFIX=name_ names its files bench/results/tradeoff_name_<knob>; PAVETWIN=binary runs another build.
set -euo pipefail
cd "$(dirname "$0")/../.."
work=$(mktemp -d)
sed -e "s/gyrate: {gyrations: 60, stop_height: 55 mm}/gyrate: {gyrations: 12}/" data/scenes/gyratory_small.yaml \
  > "$work/gyratory_12.yaml"
trap 'rm -rf "$work"' EXIT
IFS=';' read -ra knobs <<< "${KNOBS:-speedup.time_compression=25,50,100;speedup.stiffness_scale=0.02,0.01,0.005;time.step_fraction=0.1,0.2,0.3;speedup.density_scale=1,10,30}"
for knob in "${knobs[@]}"; do
  name=${knob%%=*}
  seeds=${SEEDS:-1}
  suffix=$([[ $seeds -gt 1 ]] && echo "_seeds$seeds" || true)
  "${PAVETWIN:-build/apps/pavetwin}" -q tradeoff "${SCENE:-$work/gyratory_12.yaml}" --vary "$knob" --seeds "$seeds" --out "$work/$name" > /dev/null
  { echo "# bench/tradeoff/run_tradeoff.sh: ${SCENE:-gyratory_small cut to 12 gyrations}, 2 threads, $seeds seed(s) a value"; cat "$work/$name/tradeoff.csv"; } \
    > "bench/results/tradeoff_${PREFIX:-}${name#*.}$suffix.csv"
  cp "$work/$name/tradeoff.svg" "bench/results/tradeoff_${PREFIX:-}${name#*.}$suffix.svg"
  cat "bench/results/tradeoff_${PREFIX:-}${name#*.}$suffix.csv"
done
