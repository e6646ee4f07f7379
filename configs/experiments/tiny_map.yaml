# A deliberately small map task (two MPEG-7 silhouettes at 48 boundary samples, no figures or
# meshes) used as the base of ablation_tiny.yaml and by the tests. Runs in well under a second.
#   fdaqc run configs/experiments/tiny_map.yaml --out runs/tiny_map
task: map
dataset:
  manifest: ../../data/mpeg7/manifest.csv
  n_samples: 48
map:
  source: apple-1
  target: Heart-1
  figures: false
  meshes: false
registrar: {type: shift_sparse_dp}
mesher: {type: distmesh}
beltrami_solver: {type: lbs_cholmod}
overlap_corrector: {type: truncate_smooth}
