# Betula pendula 339 -> Olea europaea 342 (leaf_mapping_dissimilar.yaml) with the leaf tip and
# base (petiole end) of both leaves as boundary landmarks: the correspondence is forced through
# tip <-> tip and base <-> base (docs/registration.md, "Boundary landmarks as constraints";
# the points and how they were chosen: data/kew_leaves/PROVENANCE.md).
#   fdaqc run configs/experiments/leaf_mapping_dissimilar_tip_base.yaml --out runs/leaf_mapping_dissimilar_tip_base
# Paths are relative to this file.
task: map
dataset:
  manifest: ../../data/kew_leaves/tip_base_manifest.csv
  n_samples: 200
  loading:
    image: {open_radius: 3}
  boundary_landmarks: {landmarks: [0, 1]}  # landmark 0 = tip, 1 = base, both on the outline
map:
  source: Betula_Pendula_339
  target: Olea_Europaea_342
registrar: {type: shift_sparse_dp}
mesher: {type: distmesh}
beltrami_solver: {type: lbs_cholmod}
overlap_corrector: {type: truncate_smooth}
