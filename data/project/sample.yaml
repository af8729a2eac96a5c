# The bundled sample project (`pavetwin run` with no argument): a phantom CT core of irregular coated
# grains stands in for the lab scan until a real asphalt scan ships; its grains are labelled and
# reconstructed as sphere clusters, and the small gyratory compaction is made of them (each Table 5
# band draws the scanned grains of its size). Paths are relative to this file; outputs go to `output`.
name: sample
output: out/run
scan:
  phantom: {size: [200, 200, 60], voxel: 0.5 mm, seed: 2, count: 500, coat: 1.35, noise: 8, grains: irregular}
  # stack: ../ct/soil_xct_10        # a real stack instead (then: voxel: 0.1 mm, core: none)
  core: circle                      # the phantom's known specimen circle (a real stack: cylinder)
  method: otsu3
  # envelope: auto                  # a real stack: leave out air connected to the outside (a phantom: off)
reconstruct:                        # the scan's grains as sphere clusters (a template library)
  spheres: 8
  method: greedy
  max_grains: 60                    # the largest 60 grains not cut by the scan's edge
simulate:
  scene: ../scenes/gyratory_small_grains.yaml
  grains: scan                      # the sample's clumps are the scan's grains (scene: the scene's own particles)
compare:
  bins: 30
  voxel: 0.25 mm
