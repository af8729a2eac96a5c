# The paper's field compaction (sec. 5.4, PHYSICS.md §7): the 600 x 400 x 90 mm mat (Table 5 field:
# 60 321 spheres) poured onto the base course, then two passes of the drum slice (D = 1220 mm, 200 mm
# wide over CL and CR, 4.6 kN) rolling without slip at 1 m/s from x = -300 mm to +300 mm and back;
# the tracked particle of Table 6 (nearest (-62, -2, 87) mm).
# SPEED-UPS (explicit, repeated in every output): aggregate stiffness x 0.01, density x 10
# (weights kept), no time compression; the fines kept at their mass. Until the bonds form at 0.5 s
# the steps are 0.2 of the critical step without them (time.before_bonds: 7.2 us against 1.2 us; the
# loose fall in 69 000 steps instead of 413 000; the poured mat within 0.08 points of air void and
# pass 1 within 0.1 points and 0.6 mm of drum height of a run at 1.2 us throughout;
# bench/results/paper.md). 40-80 minutes a pass on 2 cores. `time: {step_fraction: 0.5}` ran the passes in 34 and 31 minutes and left the mat as 0.2 does
# (within 0.03 points of air void and 0.25 mm of drum height), but its stability margin is thin (0.8 blew up
# on the small roller with its fines kept; bench/results/tradeoff.md): not bundled. `--resume
# --new-time-step` continues a run at a changed step. `fines_mass_scale: 16, fines_below: 5.6 mm` in
# the speedup line makes the step 4x larger and a pass 21 minutes, but the pour no longer settles by
# its 1.5 s limit and the rolled mat stays 0.6-2.5 points of air void looser after pass 1
# (bench/results/paper.md): not bundled.
name: roller_field
speedup: {stiffness_scale: 0.01, density_scale: 10, materials: [aggregate]}
materials:
  - {name: aggregate, density: 2650 kg/m^3, youngs_modulus: 52 GPa, poisson_ratio: 0.3}
  - {name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}
  - {name: base_course, density: 2100 kg/m^3, youngs_modulus: 350 MPa, poisson_ratio: 0.35}
temperature: 150 C
interactions:
  - between: [aggregate, aggregate]
    normal: evcm
    restitution: 0.3
    friction: 0.7
    rolling: constant_torque
    rolling_friction: 0.01
    bond_damping: 0.1
    bond_start: 0.5 s          # bonds form once the pour has come to rest
    rebond: true
    # ASSUMPTIONS (the paper prints no strengths): hot mortar bond strengths at 150 C, rising
    # 1.5 % per kelvin of cooling (the exponential shape of Fig. 7).
    tensile_strength: 30 kPa
    compressive_strength: 300 kPa
    shear_strength: 30 kPa
    strength_temperature: 150 C
    strength_decay: 0.015 1/K
  - {between: [aggregate, steel], restitution: 0.5, friction: 0.3, rolling: constant_torque, rolling_friction: 0.01}
  - {between: [aggregate, base_course], restitution: 0.5, friction: 0.3, rolling: constant_torque, rolling_friction: 0.01}
particles:
  region: {shape: box, min: [-300 mm, -200 mm, 0 mm], max: [300 mm, 200 mm, 200 mm]}
  seed: 4
  table5: {sample: field, material: aggregate}
walls:
  - {name: base, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: base_course}
  - {name: left, shape: plane, point: [-300 mm, 0 mm, 0 mm], normal: [1, 0, 0], material: steel}
  - {name: right, shape: plane, point: [300 mm, 0 mm, 0 mm], normal: [-1, 0, 0], material: steel}
  - {name: front, shape: plane, point: [0 mm, -200 mm, 0 mm], normal: [0, 1, 0], material: steel}
  - {name: back, shape: plane, point: [0 mm, 200 mm, 0 mm], normal: [0, -1, 0], material: steel}
  - {name: drum, shape: drum, centre: [-300 mm, 0 mm, 830 mm], axis: [0, 1, 0], radius: 610 mm, length: 200 mm, material: steel}
roller:
  drum: drum
  speed: 1 m/s
  load: 4.6 kN                 # a slice of a 5 t tandem roller
  travel: 600 mm               # drum centre from x = -300 mm to +300 mm and back
  mat: {min: [-300 mm, -200 mm, 0 mm], max: [300 mm, 200 mm, 90 mm]}
  slices: 9
  sectors: [LL, CL, CR, RR]
  track: [-62 mm, -2 mm, 87 mm]
time: {step_fraction: 0.2, before_bonds: {step_fraction: 0.2}}
stages:
  - name: pour
    settle: {kinetic_ratio: 1e-4, min_time: 0.2 s, max_time: 1.5 s}
  - {name: pass 1, pass: forward}
  - {name: pass 2, pass: backward}
output: {folder: out/roller_field, snapshot_every: 0.05 s, history_every: 1 ms, checkpoint_every: 0.2 s}
