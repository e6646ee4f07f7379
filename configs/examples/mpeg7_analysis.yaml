# Pairwise FDA-QC analysis of a small MPEG-7 subset (outlines only, no landmarks).
#   fdaqc analyze configs/examples/mpeg7_analysis.yaml
task: analyze
dataset:
  manifest: ../../data/mpeg7/manifest.csv
  n_samples: 100
registrar: {type: shift_sparse_dp}
mesher: {type: distmesh}
beltrami_solver: {type: lbs_cholmod}
overlap_corrector: {type: truncate_smooth}
clusterer: {type: gen_communities}
analysis:
  permutations: 999
