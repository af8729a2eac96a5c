#!/usr/bin/env bash
# Throughput of pavetwin on 1 and 2 threads (OpenMP), against a reference measured in the same run:
# - lab, field: the shared settled beds (shared/bench) against LIGGGHTS 3.8 (MPI ranks), same
#   physics, time step and skin;
# - evcm: the paper-size EVCM gyratory (data/scenes/gyratory_lab.yaml, the fines' mass at 1:
#   bench/evcm_start.sh) for 5000 steps from a
#   checkpoint at t = 0.6 s (bonds formed at 0.5 s, ram seating), against pavetwin's own Hertz-Mindlin
#   lab bed (LIGGGHTS has no Burgers bonds); the checkpoint is made first (about 2 minutes);
# - clump: bench/clump_bed.yaml (700 two-sphere clumps and 1200 spheres in the lab mould) for 5000
#   steps from its t = 0.3 s checkpoint, against the same Hertz-Mindlin lab bed (LIGGGHTS-PUBLIC has
#   no multisphere).
# The engines run alternately, REPEATS times each; the best and the worst of each are kept (the host's
# speed drifts).
# Usage: bench/run_bench.sh [lab|field|evcm|clump|all] [REPEATS]     (from the repository root, after a build)
# Writes bench/results/throughput.md (with bench/results/throughput_notes.md, the run's notes, when
# present) and .csv, with the share of pavetwin's loop outside its threaded
# phases (one thread works) and its threads' waiting at the pair passes' ends (summary.json's
# time_breakdown, of the best run), and on the 2-thread rows the two cores' yardstick: two
# single-thread copies of the same run at once, pinned to cores 0 and 1 (taskset), their rates summed.
set -euo pipefail
cd "$(dirname "$0")/.."
which="${1:-all}"
repeats="${2:-3}"
source bench/rates.sh
source bench/evcm_start.sh

csv=bench/results/throughput.csv
[[ -f "$csv" && "$which" != all ]] && head -1 "$csv" | grep -q two_copies ||
  echo "scene,threads,pavetwin_best,pavetwin_worst,reference,reference_best,reference_worst,ratio,single_thread_share,pair_pass_wait_share,two_copies" > "$csv"
for scene in lab_bed field_bed gyratory_lab_evcm clump_bed; do
  # Each scene's file and, for those timed from a checkpoint, its start folder.
  file=bench/$scene.yaml; start=
  case "$scene" in
    lab_bed) [[ "$which" == all || "$which" == lab ]] || continue ;;
    field_bed) [[ "$which" == all || "$which" == field ]] || continue ;;
    gyratory_lab_evcm)
      [[ "$which" == all || "$which" == evcm ]] || continue
      file=$evcm_scene; start=$work/evcm_start
      make_evcm_start "$start" ;;
    clump_bed)
      [[ "$which" == all || "$which" == clump ]] || continue
      start=$work/clump_start
      ./build/apps/pavetwin -q simulate "$file" --out "$start" --max-steps 36600 >/dev/null ;;
  esac
  grep -v "^$scene," "$csv" > "$work/rows.csv" || true
  cp "$work/rows.csv" "$csv"
  steps=$([[ $scene == field_bed ]] && echo 1000 || echo 5000)
  for threads in 1 2; do
    ps=(); rs=(); cs=(); shares="$work/shares.txt"; : > "$shares"
    for ((i = 0; i < repeats; i++)); do
      if [[ -n $start ]]; then
        ps+=("$(SHARES=$shares resumed_rate "$file" "$start" "$threads")")
        rs+=("$(pavetwin_rate lab_bed "$threads")"); reference="pavetwin Hertz-Mindlin lab bed"
      else
        ps+=("$(SHARES=$shares pavetwin_rate "$scene" "$threads")"); rs+=("$(liggghts_rate "$scene" "$threads" "$steps")"); reference="LIGGGHTS 3.8"
      fi
      [[ $threads == 2 && $(nproc) -ge 2 ]] && cs+=("$(two_copies_rate "$file" "$start")")
    done
    python3 - "$scene" "$threads" "$reference" "${ps[*]}" "${rs[*]}" "$shares" "${cs[*]:-}" <<'PY' | tee -a "$csv"
import sys
scene, threads, ref, ps, rs = sys.argv[1], sys.argv[2], sys.argv[3], list(map(float, sys.argv[4].split())), list(map(float, sys.argv[5].split()))
best = max((list(map(float, line.split())) for line in open(sys.argv[6])), key=lambda row: row[0])
copies = f"{max(map(float, sys.argv[7].split())):.4g}" if sys.argv[7].strip() else ""
print(f"{scene},{threads},{max(ps):.4g},{min(ps):.4g},{ref},{max(rs):.4g},{min(rs):.4g},{max(ps) / max(rs):.3f},{best[1]:.3f},{best[2]:.3f},{copies}")
PY
  done
done
python3 - "$repeats" <<'PY'
import csv, os, sys
rows = list(csv.DictReader(open("bench/results/throughput.csv")))
out = ["# Throughput: pavetwin against LIGGGHTS 3.8 and its own Hertz-Mindlin rate", "",
       f"Command: `bash bench/run_bench.sh all {sys.argv[1]}` (alternating runs; best and worst of {sys.argv[1]}). Particle-steps",
       "per second of the time loop. Beds: same physics, time step (5e-6 s) and skin (1 mm) from the shared",
       "settled beds. EVCM: `data/scenes/gyratory_lab.yaml` with the fines' mass at 1 (`bench/evcm_start.sh`; 3054 spheres, bonded since 0.5 s, ram seating) for",
       "5000 steps from its t = 0.6 s checkpoint, against the Hertz-Mindlin lab bed in the same run. Clumps:",
       "`bench/clump_bed.yaml` (700 two-sphere clumps, 1200 spheres) for 5000 steps from its t = 0.3 s checkpoint.",
       "A single scene's rerun (`run_bench.sh clump 3`) replaces its own rows only.", ""]
# The host of the last invocation, as the kernel reports it (rates move with it).
models = [l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")]
out += [f"Host of the last invocation: {models[0] if models else 'unknown CPU'}, {os.cpu_count()} logical cores.", ""]
# What the person who ran it noted (the commit, the host, which invocation gave which rows): kept in
# its own file, so that a rerun does not lose it.
notes = "bench/results/throughput_notes.md"
if os.path.exists(notes):
    out += open(notes).read().strip().split("\n") + [""]
out += [
       "Single-thread share: the part of pavetwin's loop outside its threaded phases (kicks and drifts, the",
       "neighbour search, the pair passes), where one thread works; pair-pass wait: the threads' idle share",
       "of the pair passes (both from summary.json's time_breakdown, of pavetwin's best run). Two copies",
       "(2-thread rows): two single-thread runs of the same scene at once, pinned to cores 0 and 1, their",
       "rates summed (best of the repeats): what the two cores give work that shares nothing.", "",
       "| scene | threads | pavetwin best (worst) | reference | reference best (worst) | ratio of the bests | single-thread share | pair-pass wait | two copies |",
       "|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    out.append(f"| {r['scene']} | {r['threads']} | {float(r['pavetwin_best']):.3g} ({float(r['pavetwin_worst']):.3g}) | "
               f"{r['reference']} | {float(r['reference_best']):.3g} ({float(r['reference_worst']):.3g}) | {r['ratio']} | "
               f"{r['single_thread_share']} | {r['pair_pass_wait_share']} | {(r.get('two_copies') or '—')} |")
scale, copies = {}, {}
for r in rows:
    scale.setdefault(r["scene"], {})[r["threads"]] = float(r["pavetwin_best"])
    if r.get("two_copies"):
        copies[r["scene"]] = float(r["two_copies"])
out.append("")
for s, v in scale.items():
    if "1" in v and "2" in v:
        line = f"- {s}: pavetwin 1 -> 2 threads: {v['2'] / v['1']:.2f}x"
        if s in copies:
            line += f"; two single-thread copies at once: {copies[s] / v['1']:.2f}x of one"
        out.append(line)
open("bench/results/throughput.md", "w").write("\n".join(out) + "\n")
PY
cat bench/results/throughput.md
