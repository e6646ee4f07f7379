# The paper's first figure maps an Urtica dioica leaf onto a Euonymus japonicus leaf: two very
# different outlines. Neither species is among the shipped Kew silhouettes; the closest pair is
# Betula pendula (stand-in for Urtica: ovate, coarsely and doubly toothed margin, acuminate
# tip) -> Olea europaea (stand-in for Euonymus: elliptic, entire, smooth margin).
#   fdaqc run configs/experiments/leaf_mapping_dissimilar.yaml --out runs/leaf_mapping_dissimilar
# Outputs as in leaf_mapping_acer.yaml. Paths are relative to this file.
task: map
dataset:
  manifest: ../../data/kew_leaves/manifest.csv
  n_samples: 200
  loading:
    image: {open_radius: 3}
map:
  source: Betula_Pendula_339
  target: Olea_Europaea_342
registrar: {type: shift_sparse_dp}
mesher: {type: distmesh}
beltrami_solver: {type: lbs_cholmod}
overlap_corrector: {type: truncate_smooth}
