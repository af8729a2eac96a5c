#!/usr/bin/env bash
# `pavetwin simulate` under mpirun (ctest label mpi): on one rank it is the plain run byte for byte;
# on two it runs the scene decomposed (clumps and a watched pair included), says so in summary.json and
# resumes on one process; what the decomposition refuses ends every rank with the reason and a non-zero status, never a hang.
# Usage: mpi_simulate.sh PAVETWIN MPIEXEC DATA_DIR FIXTURES_DIR
set -euo pipefail
exe=$1 mpiexec=$2 data=$3 fixtures=$4
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
ranks() { local n=$1; shift; "$mpiexec" -n "$n" --oversubscribe --bind-to none "$@"; }
fail() { echo "mpi_simulate: $*" >&2; exit 1; }

# One rank: the plain process's outputs, byte for byte (a box, the gyratory, the roller, clumps).
for scene in drop_box gyratory_small roller_small clump_pour; do
  "$exe" -q simulate "$data/scenes/$scene.yaml" --out "$out/plain_$scene" --threads 1 --max-steps 3000
  ranks 1 "$exe" -q simulate "$data/scenes/$scene.yaml" --out "$out/one_$scene" --threads 1 --max-steps 3000
  cmp "$out/plain_$scene/history.csv" "$out/one_$scene/history.csv" || fail "$scene: one rank's history differs from the plain run's"
  cmp "$out/plain_$scene/particles_00000.vtp" "$out/one_$scene/particles_00000.vtp" || fail "$scene: one rank's first snapshot differs"
done

# Two ranks to the end, then a stop part-way and a resume on one process.
ranks 2 "$exe" -q simulate "$fixtures/tiny_gyratory.yaml" --out "$out/two" --threads 1
grep -q '"ranks": 2' "$out/two/summary.json" || fail "summary.json does not say 2 ranks"
[[ $(grep -c '^3,' "$out/two/gyrations.csv") == 1 ]] || fail "gyrations.csv lacks its third gyration (or has it twice)"
ranks 2 "$exe" -q simulate "$fixtures/tiny_gyratory.yaml" --out "$out/resumed" --threads 1 --max-steps 7000
grep -q '"finished": false' "$out/resumed/summary.json" || fail "the run told to stop at step 7000 (of about 14 000) finished"
"$exe" -q simulate "$fixtures/tiny_gyratory.yaml" --out "$out/resumed" --threads 1 --resume
grep -q '"resumed": true' "$out/resumed/summary.json" || fail "the resume on one process did not resume"
# Heights per gyration agree to 0.01 mm (the ranks add forces in another order: rounding, grown).
paste -d, <(tail -n +3 "$out/two/gyrations.csv") <(tail -n +3 "$out/resumed/gyrations.csv") |
  awk -F, '{ d = $3 - $10; if (d < 0) d = -d; if (d > 0.01) bad = 1 } END { exit bad }' ||
  fail "the resumed run's heights differ from the uninterrupted one's by more than 0.01 mm"

# Clumps on two ranks: every sphere in the final file with its body as one process names it; a stop
# part-way resumes on one process where the uninterrupted run ends (to 1 um: rounding, grown).
"$exe" -q simulate "$fixtures/tiny_clump_pour.yaml" --out "$out/clumps_plain" --threads 1
ranks 2 "$exe" -q simulate "$fixtures/tiny_clump_pour.yaml" --out "$out/clumps" --threads 1
grep -q '"ranks": 2' "$out/clumps/summary.json" || fail "tiny_clump_pour: summary.json does not say 2 ranks"
members() { tail -n +2 "$1/particles_final.csv" | cut -d, -f1,5,7 | sort -n; }
cmp <(members "$out/clumps_plain") <(members "$out/clumps") || fail "tiny_clump_pour: the spheres' bodies differ from one process's"
ranks 2 "$exe" -q simulate "$fixtures/tiny_clump_pour.yaml" --out "$out/clumps_resumed" --threads 1 --max-steps 15000
grep -q '"finished": false' "$out/clumps_resumed/summary.json" || fail "tiny_clump_pour: the run told to stop at step 15000 finished"
"$exe" -q simulate "$fixtures/tiny_clump_pour.yaml" --out "$out/clumps_resumed" --threads 1 --resume
grep -q '"resumed": true' "$out/clumps_resumed/summary.json" || fail "tiny_clump_pour: the resume on one process did not resume"
paste -d, <(tail -n +2 "$out/clumps/particles_final.csv" | sort -n) <(tail -n +2 "$out/clumps_resumed/particles_final.csv" | sort -n) |
  awk -F, '{ d = ($2 - $15)^2 + ($3 - $16)^2 + ($4 - $17)^2; if ($1 != $14 || d > 1e-12) bad = 1 } END { exit bad || NR != 90 }' ||
  fail "tiny_clump_pour: the resumed run's spheres differ from the uninterrupted one's by more than 1 um"

# A watched pair across ranks (the plate test's two particles, one on each rank): its force, overlap
# and moments in the history as one process writes them.
plate="$data/scenes/plate/plate_mortar_1p0mm_s.yaml"
"$exe" -q simulate "$plate" --out "$out/plate_plain" --threads 1 --max-steps 300000
ranks 2 "$exe" -q simulate "$plate" --out "$out/plate" --threads 1 --max-steps 300000
grep -q '"ranks": 2' "$out/plate/summary.json" || fail "plate: summary.json does not say 2 ranks"
pair_columns() { cut -d, -f1,7-12 "$1/history.csv"; }
[[ $(pair_columns "$out/plate" | wc -l) -gt 80 ]] || fail "plate: the 2-rank history is too short"
cmp <(pair_columns "$out/plate_plain") <(pair_columns "$out/plate") || fail "plate: the watched pair's columns differ from one process's"

# Refused: more ranks than particles (every rank says why and the job ends with an error, never a hang).
if ranks 3 "$exe" -q simulate "$plate" --out "$out/plate3" --threads 1 > "$out/plate3.log" 2>&1; then
  fail "3 ranks ran a 2-particle scene"
fi
grep -q "without a domain" "$out/plate3.log" || { cat "$out/plate3.log"; fail "the refusal does not say a rank would be left without a domain"; }
echo "mpi_simulate: passed"
