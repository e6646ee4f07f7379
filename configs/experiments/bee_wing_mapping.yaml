# One pair of the honey bee experiment (paper §4.3, the FDA-QC workflow figure): the source
# wing's mesh with its 19 vein landmarks as fixed vertices, mapped onto the target wing with the
# boundary registered elastically and the landmarks as hard constraints.
#   fdaqc run configs/experiments/bee_wing_mapping.yaml --out runs/bee_wing_mapping
# Paths are relative to this file.
task: map
dataset:
  manifest: ../../data/bee_wings/manifest.csv
  n_samples: 200
  use_landmarks: true
  loading:
    image: {preset: bee_wing}
map:
  source: AT-0001-031-003682-L
  target: AT-0002-046-003652-R
registrar: {type: shift_sparse_dp}
mesher: {type: distmesh}
beltrami_solver: {type: lbs_cholmod}
# overlap_corrector: the default, laplacian_smooth (docs/qc.md "The default corrector");
# `--set preset=paper` runs the paper's truncate_smooth loop on the uniform mesh.
