#!/usr/bin/env bash
# Where the EVCM gyratory's and the clump bed's steps spend their time, and an A/B of two binaries on
# them: 5000 steps from the starts that bench/run_bench.sh times (the paper-size gyratory at t = 0.6 s,
# the clump bed at 0.3 s), on 1 and 2 threads, the binaries alternating, REPEATS times each. Prints
# one line a run: scene, threads, binary, particle-steps/s and (for a binary that writes it) the
# shares of summary.json's time_breakdown.
# Usage: bench/run_breakdown.sh [REPEATS] [BINARY ...]   (from the repository root, after a build;
# the default binary is build/apps/pavetwin, which also makes the starts)
set -euo pipefail
cd "$(dirname "$0")/.."
repeats="${1:-1}"
shift || true
binaries=("$@")
(( ${#binaries[@]} )) || binaries=(build/apps/pavetwin)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source bench/evcm_start.sh
make_evcm_start "$work/evcm_start"
./build/apps/pavetwin -q simulate bench/clump_bed.yaml --out "$work/clump_start" --max-steps 36600 >/dev/null
for scene in evcm clump; do
  file=$([[ $scene == evcm ]] && echo "$evcm_scene" || echo bench/clump_bed.yaml)
  for threads in 1 2; do
    for ((i = 0; i < repeats; i++)); do
      for b in "${!binaries[@]}"; do
        rm -rf "$work/run" && cp -r "$work/${scene}_start" "$work/run"
        "${binaries[$b]}" -q simulate "$file" --threads "$threads" --out "$work/run" --resume --max-steps 5000 >/dev/null
        python3 - "$work/run/summary.json" "$scene" "$threads" "$b" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
line = f"{sys.argv[2]} {sys.argv[3]} binary{sys.argv[4]} {s['particle_steps_per_s']:.3g}"
t = s.get("time_breakdown")
if t:
    loop = s["loop_wall_time_s"]
    line += " " + " ".join(f"{k[:-2]}={100 * v / loop:.1f}%" for k, v in t.items() if k.endswith("_s"))
    line += f" single_thread_share={t['single_thread_share']:.3f} pair_pass_wait={t['pair_pass_wait_share']:.3f}"
print(line)
PY
      done
    done
  done
done
