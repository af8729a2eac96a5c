# Throughput scene: the shared nearly settled field bed (60 321 spheres in a 600 x 400 mm box), with
# the physics it was settled with (shared/bench/README.md), matching bench/liggghts/field_bed.in.
name: bench_field_bed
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
  file: ../../shared/bench/field_bed_60321.csv
  material: aggregate
walls:
  - {name: floor, shape: plane, point: [0 m, 0 m, 0 m], normal: [0, 0, 1], material: wall}
  - {name: x0, shape: plane, point: [0 m, 0 m, 0 m], normal: [1, 0, 0], material: wall}
  - {name: x1, shape: plane, point: [600 mm, 0 m, 0 m], normal: [-1, 0, 0], material: wall}
  - {name: y0, shape: plane, point: [0 m, 0 m, 0 m], normal: [0, 1, 0], material: wall}
  - {name: y1, shape: plane, point: [0 m, 400 mm, 0 m], normal: [0, -1, 0], material: wall}
time: {step: 5e-6 s}
neighbors: {skin: 1 mm}
stages:
  - {name: run, duration: 0.005 s}
output: {folder: out/bench/field_bed, history_every: 1 s}
