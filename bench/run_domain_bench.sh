#!/usr/bin/env bash
# The MPI domain decomposition's throughput (issue 20) on the shared settled beds, in one run: pavetwin
# on 2 MPI ranks of 1 thread (bench/domain_bed.cpp), pavetwin on 2 OpenMP threads (`pavetwin simulate`),
# pavetwin's Domain on 1 rank (the plain System), and LIGGGHTS 3.8 on 2 MPI ranks; the four alternate,
# REPEATS times each, best and worst kept. Also the exchanges' volume and time per step at 2 ranks.
# evcm: the paper-size EVCM gyratory (data/scenes/gyratory_lab.yaml, the fines' mass at 1:
# bench/evcm_start.sh) for 5000 steps from its
# t = 0.6 s checkpoint (made first, about 2 minutes; bonds formed, ram seating), the same with
# `pavetwin simulate --resume` on 2 threads (LIGGGHTS has no Burgers bonds: no LIGGGHTS column).
# clump_bed: bench/clump_bed.yaml (700 two-sphere clumps, 1200 spheres) for 5000 steps from its
# t = 0.3 s checkpoint, the same way (LIGGGHTS-PUBLIC has no multisphere).
# Usage: bench/run_domain_bench.sh [REPEATS]   (from the repository root, after scripts/build.sh -DPAVETWIN_MPI=ON,
#   which scripts/test.sh runs)
# Writes bench/results/domain.md.
set -euo pipefail
cd "$(dirname "$0")/.."
repeats="${1:-3}"
driver=build/bench/pavetwin_domain_bench
[[ -x $driver ]] || { echo "run_domain_bench: build $driver first (see the header)" >&2; exit 1; }
source bench/rates.sh
source bench/evcm_start.sh
domain_line() {  # scene ranks steps -> the driver's key=value line (the OpenMP runs keep the default wait policy)
  OMP_NUM_THREADS=1 mpirun --allow-run-as-root -np "$2" --bind-to none "$driver" "bench/$1.yaml" "$3" 100
}
rate_in() { sed -n 's/.*particle_steps_per_s=\([^ ]*\).*/\1/p'; }
make_evcm_start "$work/evcm_start"
./build/apps/pavetwin -q simulate bench/clump_bed.yaml --out "$work/clump_start" --max-steps 36600 >/dev/null
rows=()
for scene in lab_bed field_bed gyratory_lab_evcm clump_bed; do
  steps=$([[ $scene == field_bed ]] && echo 1000 || echo 5000)
  d2=(); d1=(); t2=(); l2=(); line=""
  for ((i = 0; i < repeats; i++)); do
    if [[ $scene == gyratory_lab_evcm || $scene == clump_bed ]]; then
      file=$evcm_scene start=evcm_start
      [[ $scene == clump_bed ]] && file=bench/clump_bed.yaml start=clump_start
      from=("$file" 5000 100 "$work/$start/checkpoint.bin")
      line=$(OMP_NUM_THREADS=1 mpirun --allow-run-as-root -np 2 --bind-to none "$driver" "${from[@]}"); d2+=("$(echo "$line" | rate_in)")
      t2+=("$(resumed_rate "$file" "$work/$start" 2)")
      d1+=("$(OMP_NUM_THREADS=1 mpirun --allow-run-as-root -np 1 --bind-to none "$driver" "${from[@]}" | rate_in)")
      l2+=(0)
    else
      line=$(domain_line "$scene" 2 "$steps"); d2+=("$(echo "$line" | rate_in)")
      t2+=("$(pavetwin_rate "$scene" 2)")
      d1+=("$(domain_line "$scene" 1 "$steps" | rate_in)")
      l2+=("$(liggghts_rate "$scene" 2 "$steps")")
    fi
  done
  rows+=("$scene|${d2[*]}|${t2[*]}|${d1[*]}|${l2[*]}|$line")
done
python3 - "$repeats" "${rows[@]}" <<'PY'
import sys
repeats = sys.argv[1]
out = ["# MPI domain decomposition: throughput on the shared beds", "",
       f"Command: `bash bench/run_domain_bench.sh {repeats}` (the four alternate; best and worst of {repeats}). Particle-steps per",
       "second of the time loop, same physics, time step and skin as bench/results/throughput.md. One machine,",
       "2 cores: 2 ranks of 1 thread against 2 OpenMP threads of one process and LIGGGHTS on 2 ranks.",
       "gyratory_lab_evcm: the paper-size EVCM gyratory, 5000 steps from its t = 0.6 s checkpoint (bonded, ram",
       "seating); its 2-thread figure is `pavetwin simulate --resume` (the device's recorder and the history",
       "included), the ranks' the time loop alone. clump_bed: bench/clump_bed.yaml (700 two-sphere clumps, 1200",
       "spheres), 5000 steps from its t = 0.3 s checkpoint, measured the same way.", "",
       "| bed | pavetwin 2 ranks | pavetwin 2 threads | pavetwin 1 rank | LIGGGHTS 2 ranks | 2 ranks / 1 rank | 2 ranks / LIGGGHTS |",
       "|---|---|---|---|---|---|---|"]
notes = []
for row in sys.argv[2:]:
    scene, d2, t2, d1, l2, line = row.split("|")
    v = [list(map(float, x.split())) for x in (d2, t2, d1, l2)]
    cell = lambda x: f"{max(x):.3g} ({min(x):.3g})" if max(x) > 0 else "(none)"
    versus = f"{max(v[0]) / max(v[3]):.2f}" if max(v[3]) > 0 else ("(no multisphere)" if scene == "clump_bed" else "(no Burgers bonds)")
    out.append(f"| {scene} | {' | '.join(cell(x) for x in v)} | {max(v[0]) / max(v[2]):.2f} | {versus} |")
    kv = dict(p.split("=") for p in line.split())
    notes.append(f"- {scene}, 2 ranks (last run): {float(kv['refresh_bytes_per_step']) / 1e3:.1f} kB a step in the ghosts' refresh, "
                 f"{float(kv['handover_bytes_per_step']) / 1e3:.2f} kB a step in the rebuilds' hand-overs ({kv['rebuilds']} rebuilds "
                 f"in {kv['steps']} steps), {float(kv['exchange_s_per_step_per_rank']) * 1e6:.0f} µs a step per rank in exchanges "
                 f"(of {float(kv['seconds']) / float(kv['steps']) * 1e6:.0f} µs a step).")
open("bench/results/domain.md", "w").write("\n".join(out + [""] + notes) + "\n")
PY
cat bench/results/domain.md
