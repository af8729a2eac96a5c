#!/usr/bin/env bash
# Throughput of pavetwin against LIGGGHTS 3.8 on the shared settled beds (shared/bench), same physics,
# time step and skin; 1 and 2 threads (pavetwin: OpenMP threads; LIGGGHTS: MPI ranks). The engines
# run alternately, REPEATS times each, and the best time of each is kept (the host's speed drifts).
# Usage: bench/run_bench.sh [lab|field|all] [REPEATS]     (from the repository root, after a build)
# Writes bench/results/throughput.md and .csv.
set -euo pipefail
cd "$(dirname "$0")/.."
which="${1:-all}"
repeats="${2:-3}"
shared="${PAVETWIN_SHARED:-../shared}"
command -v liggghts >/dev/null || { echo "run_bench: needs LIGGGHTS: apt-get install --no-install-recommends liggghts" >&2; exit 1; }
[[ -x build/apps/pavetwin ]] || { echo "run_bench: build first (scripts/build.sh)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp bench/liggghts/*.in "$work/"
python3 bench/liggghts/bed_to_data.py "$shared/bench/lab_bed_3054.csv" "$work/lab_bed.data" -0.08 0.08 -0.08 0.08 -0.001 0.2
python3 bench/liggghts/bed_to_data.py "$shared/bench/field_bed_60321.csv" "$work/field_bed.data" -0.001 0.601 -0.001 0.401 -0.001 0.3

pavetwin_rate() {  # scene threads -> particle-steps/s
  ./build/apps/pavetwin -q simulate "bench/$1.yaml" --threads "$2" --out "$work/out_$1" >/dev/null
  python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['particle_steps_per_s'])" "$work/out_$1/summary.json"
}
liggghts_rate() {  # scene threads steps -> particle-steps/s
  local log
  log=$(cd "$work" && mpirun --allow-run-as-root --oversubscribe -np "$2" liggghts -in "$1.in" -var steps "$3" -log none -echo none 2>&1)
  echo "$log" | awk '/^Loop time of/ {print $9 * $12 / $4}'
}

echo "scene,threads,pavetwin_particle_steps_per_s,liggghts_particle_steps_per_s,ratio" > bench/results/throughput.csv
for scene in lab_bed field_bed; do
  [[ "$which" == all || "$scene" == "${which}_bed" ]] || continue
  steps=$([[ $scene == lab_bed ]] && echo 5000 || echo 1000)
  for threads in 1 2; do
    best_p=0; best_l=0
    for ((i = 0; i < repeats; i++)); do
      p=$(pavetwin_rate "$scene" "$threads"); l=$(liggghts_rate "$scene" "$threads" "$steps")
      best_p=$(python3 -c "print(max($best_p, $p))"); best_l=$(python3 -c "print(max($best_l, $l))")
    done
    ratio=$(python3 -c "print(round($best_p / $best_l, 3))")
    echo "$scene,$threads,$best_p,$best_l,$ratio" | tee -a bench/results/throughput.csv
  done
done
python3 - <<'PY'
import csv
rows = list(csv.DictReader(open("bench/results/throughput.csv")))
out = ["# Throughput: pavetwin against LIGGGHTS 3.8", "",
       "Command: `bench/run_bench.sh all 3` (best of 3 alternating runs each). Particle-steps per second of the",
       "time loop, same physics, time step (5e-6 s) and skin (1 mm) from the shared settled beds.", "",
       "| scene | threads | pavetwin [particle-steps/s] | LIGGGHTS [particle-steps/s] | pavetwin / LIGGGHTS |",
       "|---|---|---|---|---|"]
for r in rows:
    out.append(f"| {r['scene']} | {r['threads']} | {float(r['pavetwin_particle_steps_per_s']):.3g} | "
               f"{float(r['liggghts_particle_steps_per_s']):.3g} | {r['ratio']} |")
scale = {}
for r in rows:
    scale.setdefault(r["scene"], {})[r["threads"]] = float(r["pavetwin_particle_steps_per_s"])
out.append("")
for s, v in scale.items():
    if "1" in v and "2" in v:
        out.append(f"- {s}: pavetwin 1 -> 2 threads: {v['2'] / v['1']:.2f}x")
open("bench/results/throughput.md", "w").write("\n".join(out) + "\n")
PY
cat bench/results/throughput.md
