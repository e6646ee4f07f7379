# Inspect the shipped honey bee forewings: load the 28 wing images, extract each outline with
# the bee_wing preset (light-grey wing on a lighter background), read the 19 IdentiFly
# landmarks embedded in the PNGs, and draw one figure per wing.
#   fdaqc run configs/examples/bee_wings_inspect.yaml
# Paths are relative to this file.
task: inspect
dataset:
  manifest: ../../data/bee_wings/manifest.csv
  n_samples: 200
  loading:
    image: {preset: bee_wing}
