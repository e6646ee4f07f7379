# Template-based FDA-QC of the 28 shipped honey bee forewings (23 AT, 5 ES) with their 19
# IdentiFly vein landmarks (docs/template.md): the elastic mean outline carries the mean landmark
# configuration, every wing is mapped from it with the landmarks as hard constraints, then the
# morphospace, PERMANOVA, LOO 1-NN and the morph between the AT and ES group means.
#   fdaqc template configs/examples/bee_wings_template.yaml --threads 2 --out runs/bee_template
# Paths in this file are relative to it; a relative path given with --set is read from the
# current folder.
task: template
dataset:
  manifest: ../../data/bee_wings/manifest.csv
  n_samples: 200
  use_landmarks: true
  loading:
    image: {preset: bee_wing}   # light-grey wing on a lighter background (docs/data.md)
registrar: {type: shift_sparse_dp}
mesher: {type: distmesh}
beltrami_solver: {type: lbs_cholmod}
overlap_corrector: {type: truncate_smooth}
clusterer: {type: gen_communities}
template:
  beta: 0.5
  components: 10
  groups: [AT, ES]
