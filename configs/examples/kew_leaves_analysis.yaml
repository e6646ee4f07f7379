# Pairwise FDA-QC analysis of 48 Kew leaf silhouettes (12 species x 4), a labelled outline
# collection where the boundary term matters. 2,256 ordered maps.
#   fdaqc analyze configs/examples/kew_leaves_analysis.yaml --threads 2
task: analyze
dataset:
  manifest: ../../data/kew_leaves/manifest.csv
  n_samples: 200
  loading:
    # Opening by 3 px removes the thin petioles: at 200 samples their two sides would cross.
    image: {open_radius: 3}
registrar: {type: shift_sparse_dp}
mesher: {type: distmesh}
beltrami_solver: {type: lbs_cholmod}
# overlap_corrector: the default, laplacian_smooth (docs/qc.md "The default corrector");
# `--set preset=paper` runs the paper's truncate_smooth loop on the uniform mesh.
clusterer: {type: gen_communities}
metrics:
  - {type: teichmuller_mean}
analysis:
  permutations: 999
