#!/usr/bin/env bash
# The paper's runs at full size (issue 18), in the background and resumable: never in CI.
#   lab150 | lab125 | lab100: data/scenes/gyratory_lab.yaml (3054 spheres, fines kept, the bundled
#     speed-ups) at 150, 125 or 100 C, pour, seat and 100 gyrations (or 55 mm);
#   field1 | field2: data/scenes/roller_field.yaml (60 321 spheres), case 1 (both passes at 150 C) or
#     case 2 (pass 2 at 100 C).
# Usage: [PAVETWIN=binary] [RANKS=N] bash bench/paper/run_paper.sh CASE OUTDIR [THREADS]   (starts it with setsid nohup
# and returns; the same command again resumes it from its checkpoint, on any RANKS; the log is OUTDIR/run.log).
# RANKS > 1 runs it decomposed under mpirun (the MPI build, docs/mpi.md), THREADS OpenMP threads a rank.
# FROM=FIELD1_OUTDIR (field2 only, on its first start): case 2 shares case 1's pour and pass 1, so it
# starts from case 1's checkpoint, taken while pass 1 was still running (refused once case 1's
# passes.csv has pass 1's row: its checkpoint may then be in pass 2). Case 2 alone would choose a
# smaller step than case 1 (its colder pass 2 has the stiffer mortar: 0.2 of the critical step at
# 100 C), so a case 2 from case 1 keeps case 1's step throughout (OUTDIR/case1_time_step_s; at
# 100 C that is 0.32 of the critical step), written into its scene.yaml as `time: {step: ...}`.
set -euo pipefail
cd "$(dirname "$0")/../.."
case_=${1:?CASE: lab150, lab125, lab100, field1 or field2}
out=${2:?OUTDIR}
threads=${3:-$(nproc)}
mkdir -p "$out"
if [[ -n ${FROM:-} && ! -f $out/checkpoint.bin ]]; then
  [[ $case_ == field2 ]] || { echo "run_paper: FROM is for field2 (from a field1 run)" >&2; exit 1; }
  [[ -f $FROM/checkpoint.bin ]] || { echo "run_paper: $FROM has no checkpoint" >&2; exit 1; }
  if [[ -f $FROM/passes.csv ]] && grep -q '^1,' "$FROM/passes.csv"; then
    echo "run_paper: $FROM has finished pass 1; its checkpoint may be in pass 2 (case 2 changes pass 2): start field2 afresh" >&2; exit 1
  fi
  [[ -f $FROM/scene.yaml ]] || { echo "run_paper: $FROM has no scene.yaml" >&2; exit 1; }
  # Case 1's time step, from one step of its scene (set-up only; its summary.json has the step).
  probe=$(mktemp -d)
  "${PAVETWIN:-build/apps/pavetwin}" -q simulate "$FROM/scene.yaml" --out "$probe" --threads 1 --max-steps 1 >/dev/null
  python3 -c "import json,sys; print(repr(json.load(open(sys.argv[1]))['time_step_s']))" "$probe/summary.json" > "$out/case1_time_step_s"
  rm -rf "$probe"
  for f in "$FROM"/*; do
    case $(basename "$f") in scene.yaml|run.log|summary.json) ;; *) cp -r "$f" "$out/" ;; esac
  done
fi
scene="$out/scene.yaml"
case $case_ in
  lab150|lab125|lab100)
    sed -e "s/^temperature: 150 C/temperature: ${case_#lab} C/" \
        -e "s/gyrate: {gyrations: 400, stop_height: 55 mm}/gyrate: {gyrations: 100, stop_height: 55 mm}/" \
        data/scenes/gyratory_lab.yaml > "$scene.new"
    grep -q "gyrations: 100," "$scene.new" && grep -q "^temperature: ${case_#lab} C" "$scene.new" \
      || { echo "run_paper: gyratory_lab.yaml changed; update the edits above" >&2; exit 1; } ;;
  field1) cp data/scenes/roller_field.yaml "$scene.new" ;;
  field2)
    step=()
    [[ -f $out/case1_time_step_s ]] && step=(-e "s/^time: {step_fraction: 0.2\(.*\)}$/time: {step: $(cat "$out/case1_time_step_s") s\1}/")
    sed -e "s/^name: roller_field$/name: roller_field_case2/" "${step[@]}" \
        -e "s/{name: pass 2, pass: backward}/{name: pass 2, pass: backward, temperature: 100 C}/" data/scenes/roller_field.yaml > "$scene.new"
    grep -q "pass: backward, temperature: 100 C}" "$scene.new" || { echo "run_paper: roller_field.yaml changed; update the edits above" >&2; exit 1; }
    [[ -f $out/case1_time_step_s ]] && ! grep -q "^time: {step: " "$scene.new" && { echo "run_paper: roller_field.yaml's time line changed; update the edit above" >&2; exit 1; } ;;
  *) echo "run_paper: unknown case '$case_' (lab150, lab125, lab100, field1, field2)" >&2; exit 1 ;;
esac
# A resumed run must see the scene it started with (its comments aside).
if [[ -f $scene ]] && ! cmp -s <(grep -v '^#' "$scene") <(grep -v '^#' "$scene.new"); then
  echo "run_paper: $scene differs from the case's scene; use another OUTDIR" >&2; rm -f "$scene.new"; exit 1
fi
mv "$scene.new" "$scene"
resume=$([[ -f $out/checkpoint.bin ]] && echo --resume || true)
ranks=${RANKS:-1}
launcher=()
# A SIGTERM to mpirun reaches every rank, which then gathers and writes the checkpoint: on the field
# bed that takes longer than mpirun's default wait before it kills them, so it waits a minute.
if (( ranks > 1 )); then launcher=(mpirun -np "$ranks" --bind-to none --mca odls_base_sigkill_timeout 60); fi
setsid nohup "${launcher[@]}" "${PAVETWIN:-build/apps/pavetwin}" simulate "$scene" --out "$out" --threads "$threads" $resume \
  >> "$out/run.log" 2>&1 < /dev/null &
echo "run_paper: $case_ started in $out (pid $!, $ranks rank(s) of $threads thread(s)${resume:+, resumed}); log $out/run.log"
