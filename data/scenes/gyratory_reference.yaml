# The unscaled reference (issue 18, PHYSICS.md §9): a gyratory scene small enough to run with no
# speed-up at all: aggregate at its 52 GPa, its real density, the loading in real time (viscosities as
# Table 2 gives them), the fines kept as spheres, 0.2 of the critical step. 104 coated spheres of
# Table 5's two finest bands (36 of 9.5-5.6 mm, 68 of 5.6-2 mm, counts in Table 5's ratio; diameters
# uniform in each band; lab coat factor 1.0957) in a 30 mm mould, poured (0.3 s), seated under 600 kPa
# for 0.5 s, then one gyration at 0.82 deg and 30 rpm (2 s): 4.4e7 steps of 65 ns, about 20 minutes
# on one core.
# `bash bench/tradeoff/run_reference.sh` runs it against each bundled speed-up alone and all together
# (`pavetwin tradeoff --cases`). The physics is gyratory_small's; only the sample is smaller.
name: gyratory_reference
speedup: {stiffness_scale: 1, density_scale: 1, time_compression: 1, materials: [aggregate]}
materials:
  - {name: aggregate, density: 2650 kg/m^3, youngs_modulus: 52 GPa, poisson_ratio: 0.3}
  - {name: steel, density: 7800 kg/m^3, youngs_modulus: 200 GPa, poisson_ratio: 0.3}
temperature: 150 C
interactions:
  - between: [aggregate, aggregate]
    normal: evcm
    restitution: 0.3
    friction: 0.7
    rolling: constant_torque
    rolling_friction: 0.01
    bond_damping: 0.1
    bond_start: 0.25 s         # bonds form once the pour has come to rest
    rebond: true
    # ASSUMPTIONS as in gyratory_small.yaml (the paper prints no strengths).
    tensile_strength: 30 kPa
    compressive_strength: 300 kPa
    shear_strength: 30 kPa
    strength_temperature: 150 C
    strength_decay: 0.015 1/K
  - {between: [aggregate, steel], restitution: 0.5, friction: 0.3, rolling: constant_torque, rolling_friction: 0.01}
particles:
  region: {shape: cylinder, centre: [0 mm, 0 mm, 0 mm], radius: 15 mm, bottom: 0 mm, top: 70 mm}
  seed: 1
  groups:
    - {count: 36, min_diameter: 5.6 mm, max_diameter: 9.5 mm, material: aggregate, coat_factor: 1.0957}
    - {count: 68, min_diameter: 2 mm, max_diameter: 5.6 mm, material: aggregate, coat_factor: 1.0957}
walls:
  - {name: base, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: steel}
  - {name: ram, shape: plane, point: [0 mm, 0 mm, 72 mm], normal: [0, 0, -1], material: steel}
  - {name: mould, shape: cylinder, centre: [0 mm, 0 mm, 30 mm], axis: [0, 0, 1], radius: 15 mm, material: steel}
gyratory: {mould: mould, ram: ram, base: base, angle: 0.82 deg, speed: 30 rpm, pressure: 600 kPa, ram_max_speed: 100 mm/s}
time: {step_fraction: 0.2}
stages:
  - name: pour
    settle: {kinetic_ratio: 1e-4, min_time: 0.15 s, max_time: 0.3 s}
  - name: seat ram
    duration: 0.5 s
    walls:
      - {wall: ram, servo: {pressure: 600 kPa, area: 706.86 mm^2, max_speed: 100 mm/s}}
  - name: gyrate
    gyrate: {gyrations: 1}
output: {folder: out/gyratory_reference, snapshot_every: 0.5 s, history_every: 10 ms, checkpoint_every: 0.5 s}
