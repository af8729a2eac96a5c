# Throughput scene: the shared settled lab bed (3054 spheres in the 150 mm mould), with the physics
# the bed was settled with (shared/bench/README.md), matching bench/liggghts/lab_bed.in step for step.
name: bench_lab_bed
materials:
  - {name: aggregate, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}
  # The walls have the aggregate's elastic properties (as the bed was settled) but their own
  # restitution and friction.
  - {name: wall, density: 2650 kg/m^3, youngs_modulus: 52 MPa, poisson_ratio: 0.3}
interactions:
  - {between: [aggregate, aggregate], normal: hertz, damping: liggghts, restitution: 0.3, friction: 0.7,
     rolling: constant_torque, rolling_friction: 0.01}
  - {between: [aggregate, wall], normal: hertz, damping: liggghts, restitution: 0.5, friction: 0.3,
     rolling: constant_torque, rolling_friction: 0.01}
particles:
  file: ../../shared/bench/lab_bed_3054.csv
  material: aggregate
walls:
  - {name: floor, shape: plane, point: [0 m, 0 m, 0 m], normal: [0, 0, 1], material: wall}
  - {name: mould, shape: cylinder, centre: [0 m, 0 m, 0 m], axis: [0, 0, 1], radius: 75 mm, material: wall}
time: {step: 5e-6 s}
neighbors: {skin: 1 mm}
stages:
  - {name: run, duration: 0.025 s}
output: {folder: out/bench/lab_bed, history_every: 1 s}
