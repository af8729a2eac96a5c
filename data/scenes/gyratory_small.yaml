# A small gyratory compaction (PHYSICS.md §7) for the demo and the tests: a quarter of the paper's lab
# sample (Table 5 counts x 0.25, the 5.6-2.0 mm band cut to mortar) in a 75 mm mould, so the sample
# has the paper's height (about 61 mm loose); poured, then gyrated at 0.82 deg under 600 kPa.
# SPEED-UPS (explicit, repeated in every output): aggregate stiffness x 0.01, density x 10
# (weights kept), loading time compressed 50x with the mortar's viscosities / 50; fines below
# 5.6 mm join the mortar (coat factor 1.128). Runs in about a minute on 2 cores.
# The stiffness scale is the costly one: against the aggregate's real 52 GPa it adds 7.8 mm of
# compaction in 12 gyrations of gyratory_small (bench/results/tradeoff.md, against unscaled physics).
name: gyratory_small
speedup: {stiffness_scale: 0.01, density_scale: 10, time_compression: 50, materials: [aggregate]}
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
    bond_start: 0.5 s          # bonds form once the pour has come to rest
    rebond: true               # fresh mortar contacts bond during compaction
    # ASSUMPTIONS (the paper prints no strengths): hot mortar bond strengths at 150 C, rising
    # 1.5 % per kelvin of cooling (the exponential shape of Fig. 7).
    tensile_strength: 30 kPa
    compressive_strength: 300 kPa
    shear_strength: 30 kPa
    strength_temperature: 150 C
    strength_decay: 0.015 1/K
  - {between: [aggregate, steel], restitution: 0.5, friction: 0.3, rolling: constant_torque, rolling_friction: 0.01}
particles:
  region: {shape: cylinder, centre: [0 mm, 0 mm, 0 mm], radius: 37.5 mm, bottom: 0 mm, top: 130 mm}
  seed: 3
  table5: {sample: lab, material: aggregate, fraction: 0.25, fines_cutoff: 5.6 mm}
walls:
  - {name: base, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: steel}
  - {name: ram, shape: plane, point: [0 mm, 0 mm, 135 mm], normal: [0, 0, -1], material: steel}
  - {name: mould, shape: cylinder, centre: [0 mm, 0 mm, 30 mm], axis: [0, 0, 1], radius: 37.5 mm, material: steel}
gyratory: {mould: mould, ram: ram, base: base, angle: 0.82 deg, speed: 30 rpm, pressure: 600 kPa, ram_max_speed: 50 mm/s}
time: {step_fraction: 0.2}
stages:
  - name: pour
    settle: {kinetic_ratio: 1e-4, min_time: 0.2 s, max_time: 1.5 s}
  - name: seat ram
    duration: 5 s
    walls:
      - {wall: ram, servo: {pressure: 600 kPa, area: 4417.86 mm^2, max_speed: 20 mm/s}}
  - name: gyrate
    gyrate: {gyrations: 60, stop_height: 55 mm}
output: {folder: out/gyratory_small, snapshot_every: 0.1 s, history_every: 2 ms, checkpoint_every: 0.2 s}
