# Pairwise FDA-QC analysis of a small MPEG-7 subset (outlines only, no landmarks).
#   fdaqc analyze configs/examples/mpeg7_analysis.yaml
task: analyze
dataset:
  manifest: ../../data/mpeg7/manifest.csv
  n_samples: 100
registrar: {type: shift_sparse_dp}
mesher: {type: distmesh}
beltrami_solver: {type: lbs_cholmod}
# overlap_corrector: the default, laplacian_smooth (docs/qc.md "The default corrector");
# `--set preset=paper` runs the paper's truncate_smooth loop on the uniform mesh.
clusterer: {type: gen_communities}
analysis:
  permutations: 999
