# The bundled sample project (`pavetwin run` with no argument): a phantom CT core stands in for the lab
# scan until a real asphalt scan ships; the simulation is the small gyratory compaction. About 2 minutes
# on 2 cores. Paths are relative to this file; outputs go to `output`.
name: sample
output: out/run
scan:
  phantom: {size: [200, 200, 60], voxel: 0.5 mm, seed: 2, count: 600, noise: 8}
  # stack: ../ct/soil_xct_10        # a real stack instead (then: voxel: 0.1 mm, core: none)
  core: circle                      # the phantom's known specimen circle (a real stack: cylinder)
  method: otsu3
  # envelope: auto                  # a real stack: leave out air connected to the outside (a phantom: off)
reconstruct:                        # the scan's grains as sphere clusters (a template library)
  spheres: 20
  method: greedy
  max_grains: 60                    # the largest 60 grains not cut by the scan's edge
simulate:
  scene: ../scenes/gyratory_small.yaml
compare:
  bins: 30
  voxel: 0.25 mm
