#!/usr/bin/env bash
# Instruction counts of the step loop's kernels: the yardstick for a kernel change of a few per cent
# on a host whose speed swings by more than that between runs. Valgrind's cachegrind counts the
# instructions each binary executes on one thread (the same count on every run and every host):
# - lab: the shared lab bed (bench/lab_bed.yaml), 300 steps;
# - field: the shared field bed (bench/field_bed.yaml), 40 steps;
# - evcm: the paper-size EVCM gyratory, 200 steps from its t = 0.6 s start (bench/evcm_start.sh;
#   made first with build/apps/pavetwin, about 4 minutes, unless EVCM_START names a folder holding it).
# Each count includes the run's set-up (reading the bed, the first neighbour list); the owner pass
# (System::owner_range) is the time loop's kernel alone. The binaries' outputs are compared too: a
# kernel change that should not change a result shows "same" against the first binary.
# Usage: bench/run_instructions.sh BINARY [BINARY ...]   (from the repository root, after a build;
# needs valgrind and ../shared; SCENES="field evcm" runs those only). Prints a Markdown table; record
# it with the commits compared.
set -euo pipefail
cd "$(dirname "$0")/.."
(( $# )) || { echo "usage: bench/run_instructions.sh BINARY [BINARY ...]" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "bench: needs valgrind: apt-get install valgrind" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
source bench/evcm_start.sh
start="${EVCM_START:-$work/evcm_start}"
if [[ " ${SCENES:-evcm} " == *" evcm "* && ! -f $start/checkpoint.bin ]]; then make_evcm_start "$start"; fi

echo "| scene | steps | binary | instructions | owner pass | owner pass against the first | history |"
echo "|---|---|---|---|---|---|---|"
for scene in ${SCENES:-lab field evcm}; do
  case "$scene" in
    lab) file=bench/lab_bed.yaml; steps=300 ;;
    field) file=bench/field_bed.yaml; steps=40 ;;
    evcm) file=$evcm_scene; steps=200 ;;
  esac
  first=
  for b in "$@"; do
    out="$work/run"
    rm -rf "$out"
    resume=()
    if [[ $scene == evcm ]]; then cp -r "$start" "$out"; resume=(--resume); fi
    valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file="$work/cg.out" \
      "$b" -q simulate "$file" --threads 1 --out "$out" "${resume[@]}" --max-steps "$steps" >/dev/null 2>"$work/valgrind.log"
    total=$(sed -n 's/.*I *refs: *//p' "$work/valgrind.log" | tr -d ,)
    # awk reads to the end: an early exit would stop cg_annotate with SIGPIPE, and pipefail would end the script.
    owner=$(cg_annotate "$work/cg.out" 2>/dev/null | awk '/owner_range/ && !found {gsub(",", "", $1); print $1; found = 1}')
    history=same
    if [[ -z $first ]]; then
      first=$owner; cp "$out/history.csv" "$work/history_first.csv"; history="(first)"
    else
      cmp -s "$out/history.csv" "$work/history_first.csv" || history=differs
    fi
    python3 - "$scene" "$steps" "$b" "$total" "$owner" "$first" "$history" <<'PY'
import sys
scene, steps, b, total, owner, first, history = sys.argv[1:]
print(f"| {scene} | {steps} | {b} | {int(total) / 1e6:.1f} M | {int(owner) / 1e6:.1f} M | {100 * (int(owner) / int(first) - 1):+.1f} % | {history} |")
PY
  done
done
