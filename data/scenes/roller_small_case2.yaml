# The paper's roller case 2 on the small mat (PHYSICS.md §6, Table 6): pass 1 at 150 C, pass 2 at 100 C
# (the mat cooled between passes); otherwise as roller_small.yaml: a strip of the paper's field mat,
# 240 x 120 x 45 mm (Table 5 field counts x 0.06, the 5.6-2.0 mm band cut to mortar), poured onto the
# base course, then two passes of a drum slice (D = 1220 mm, 60 mm wide over the two middle sectors,
# 23 kN/m like the paper's 4.6 kN on 200 mm) rolling without slip at 1 m/s, forth and back.
# SPEED-UPS (explicit, repeated in every output): aggregate stiffness x 0.01, density x 10
# (weights kept), no time compression; fines below 5.6 mm join the mortar (coat factor 1.128).
name: roller_small_case2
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
  region: {shape: box, min: [-120 mm, -60 mm, 0 mm], max: [120 mm, 60 mm, 110 mm]}
  seed: 4
  table5: {sample: field, material: aggregate, fraction: 0.06, fines_cutoff: 5.6 mm}
walls:
  - {name: base, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: base_course}
  - {name: left, shape: plane, point: [-120 mm, 0 mm, 0 mm], normal: [1, 0, 0], material: steel}
  - {name: right, shape: plane, point: [120 mm, 0 mm, 0 mm], normal: [-1, 0, 0], material: steel}
  - {name: front, shape: plane, point: [0 mm, -60 mm, 0 mm], normal: [0, 1, 0], material: steel}
  - {name: back, shape: plane, point: [0 mm, 60 mm, 0 mm], normal: [0, -1, 0], material: steel}
  - {name: drum, shape: drum, centre: [-100 mm, 0 mm, 735 mm], axis: [0, 1, 0], radius: 610 mm, length: 60 mm, material: steel}
roller:
  drum: drum
  speed: 1 m/s
  load: 1380 N                 # 23 kN/m x 60 mm
  travel: 200 mm               # drum centre from x = -100 mm to +100 mm and back
  mat: {min: [-120 mm, -60 mm, 0 mm], max: [120 mm, 60 mm, 40 mm]}   # measured: below the rolled surface
  slices: 9
  sectors: [LL, CL, CR, RR]
  track: [-50 mm, -1 mm, 40 mm]
time: {step_fraction: 0.2}
stages:
  - name: pour
    settle: {kinetic_ratio: 1e-4, min_time: 0.2 s, max_time: 1.5 s}
  - {name: pass 1, pass: forward}
  - {name: pass 2, pass: backward, temperature: 100 C}
output: {folder: out/roller_small_case2, snapshot_every: 0.05 s, history_every: 1 ms, checkpoint_every: 0.2 s}
