# Shared by bench/run_bench.sh and bench/run_domain_bench.sh (sourced, from the repository root):
# a work folder with the LIGGGHTS inputs and the shared beds as LIGGGHTS data, and the rate readers,
# each printing particle-steps per second.
shared="${PAVETWIN_SHARED:-../shared}"
command -v liggghts >/dev/null || { echo "bench: needs LIGGGHTS: apt-get install --no-install-recommends liggghts" >&2; exit 1; }
[[ -x build/apps/pavetwin ]] || { echo "bench: build first (scripts/build.sh)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp bench/liggghts/*.in "$work/"
python3 bench/liggghts/bed_to_data.py "$shared/bench/lab_bed_3054.csv" "$work/lab_bed.data" -0.08 0.08 -0.08 0.08 -0.001 0.2
python3 bench/liggghts/bed_to_data.py "$shared/bench/field_bed_60321.csv" "$work/field_bed.data" -0.001 0.601 -0.001 0.401 -0.001 0.3

# rate_of FOLDER prints the run's particle-steps/s; with SHARES set it also appends "rate single-thread-share
# pair-pass-wait-share" (summary.json's time_breakdown) to the file SHARES names.
rate_of() {
  python3 - "$1/summary.json" "${SHARES:-}" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(s["particle_steps_per_s"])
if sys.argv[2]:
    t = s["time_breakdown"]
    open(sys.argv[2], "a").write(f"{s['particle_steps_per_s']} {t['single_thread_share']} {t['pair_pass_wait_share']}\n")
PY
}
pavetwin_rate() {  # bench-scene threads -> particle-steps/s
  ./build/apps/pavetwin -q simulate "bench/$1.yaml" --threads "$2" --out "$work/out_$1" >/dev/null
  rate_of "$work/out_$1"
}
liggghts_rate() {  # scene ranks steps -> particle-steps/s
  local log
  log=$(cd "$work" && mpirun --allow-run-as-root --oversubscribe -np "$2" liggghts -in "$1.in" -var steps "$3" -log none -echo none 2>&1)
  echo "$log" | awk '/^Loop time of/ {print $9 * $12 / $4}'
}
resumed_rate() {  # scene-file start-folder threads -> particle-steps/s of 5000 steps from the folder's checkpoint
  rm -rf "$work/resumed" && cp -r "$2" "$work/resumed"
  ./build/apps/pavetwin -q simulate "$1" --threads "$3" --out "$work/resumed" --resume --max-steps 5000 >/dev/null
  rate_of "$work/resumed"
}
two_copies_rate() {  # scene-file [start-folder] -> the summed particle-steps/s of two 1-thread runs at once,
  # pinned to cores 0 and 1 (with a start folder: 5000 steps from its checkpoint): what the two cores
  # give two processes that share nothing, the yardstick of the 2-thread rate
  local c pids=()
  for c in 0 1; do
    rm -rf "$work/copy$c"
    [[ -z ${2:-} ]] || cp -r "$2" "$work/copy$c"
    taskset -c "$c" ./build/apps/pavetwin -q simulate "$1" --threads 1 --out "$work/copy$c" ${2:+--resume --max-steps 5000} >/dev/null &
    pids+=($!)
  done
  wait "${pids[@]}"
  echo $(( $(rate_of "$work/copy0" | cut -d. -f1) + $(rate_of "$work/copy1" | cut -d. -f1) ))
}
