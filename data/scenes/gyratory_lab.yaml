# The paper's gyratory compaction (sec. 5.3, PHYSICS.md §7): the whole lab sample (Table 5: 3054
# spheres, coat factor 1.0957 from the mortar volume) poured into the 150 mm mould, seated under
# 600 kPa, then gyrated at 0.82 deg and 30 rpm until 55 mm (or 400 gyrations).
# SPEED-UPS (explicit, repeated in every output): aggregate stiffness x 0.01, density x 10
# (weights kept), loading time compressed 50x with the mortar's viscosities / 50; the fines kept, their
# mass and inertia x 4 (the 5.6-2 mm spheres, weights kept: the time step doubles; at 100 gyrations
# 58.16 mm against 58.03 and 58.25 mm for two packings at x 1, bench/results/paper.md).
# The stiffness scale is the costly one: against the aggregate's real 52 GPa it adds 7.8 mm of
# compaction in 12 gyrations of gyratory_small (bench/results/tradeoff.md, against unscaled physics).
# About 14 minutes for pour, seat and 100 gyrations on 2 MPI ranks (docs/mpi.md); at these settings
# the sample stalls near 58 mm, held by its mortar bonds (bench/results/paper.md).
name: gyratory_lab
speedup: {stiffness_scale: 0.01, density_scale: 10, time_compression: 50, fines_mass_scale: 4, fines_below: 5.6 mm, materials: [aggregate]}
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
  region: {shape: cylinder, centre: [0 mm, 0 mm, 0 mm], radius: 75 mm, bottom: 0 mm, top: 130 mm}
  seed: 3
  table5: {sample: lab, material: aggregate}
walls:
  - {name: base, shape: plane, point: [0 mm, 0 mm, 0 mm], normal: [0, 0, 1], material: steel}
  - {name: ram, shape: plane, point: [0 mm, 0 mm, 135 mm], normal: [0, 0, -1], material: steel}
  - {name: mould, shape: cylinder, centre: [0 mm, 0 mm, 30 mm], axis: [0, 0, 1], radius: 75 mm, material: steel}
gyratory: {mould: mould, ram: ram, base: base, angle: 0.82 deg, speed: 30 rpm, pressure: 600 kPa, ram_max_speed: 50 mm/s}
time: {step_fraction: 0.2}
stages:
  - name: pour
    settle: {kinetic_ratio: 1e-4, min_time: 0.2 s, max_time: 1.5 s}
  - name: seat ram
    duration: 5 s
    walls:
      - {wall: ram, servo: {pressure: 600 kPa, area: 17671.46 mm^2, max_speed: 20 mm/s}}
  - name: gyrate
    gyrate: {gyrations: 400, stop_height: 55 mm}
output: {folder: out/gyratory_lab, snapshot_every: 0.1 s, history_every: 2 ms, checkpoint_every: 0.2 s}
