# Shared by the benchmark scripts (sourced, from the repository root, with $work set): the EVCM
# gyratory they time and its start. The scene is data/scenes/gyratory_lab.yaml with the fines' mass
# at 1 (the bundled scene scales it by 4, which doubles its step but not the cost of a step), so that
# the rows stay comparable with those recorded before the scene bundled it; the start is its
# checkpoint at t = 0.6 s (430 000 steps of 1.398 us: bonds formed at 0.5 s, the ram seating).
evcm_scene="$work/gyratory_lab_evcm.yaml"
sed -e "s/ fines_mass_scale: 4, fines_below: 5.6 mm,//" data/scenes/gyratory_lab.yaml > "$evcm_scene"
grep -q "fines_mass_scale" "$evcm_scene" && { echo "bench: gyratory_lab.yaml's fines' mass changed; update bench/evcm_start.sh" >&2; exit 1; }
make_evcm_start() {  # FOLDER: the scene's checkpoint at t = 0.6 s
  ./build/apps/pavetwin -q simulate "$evcm_scene" --out "$1" --max-steps 430000 >/dev/null
}
