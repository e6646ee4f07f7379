# Template-based FDA-QC of the 48 Kew leaf silhouettes (12 species x 4, docs/template.md): the
# elastic mean outline, 48 maps from it (instead of 2,256 pairs), the morphospace (tangent PCA of
# the boundary, PCA of the Beltrami coefficients, joint PCA with beta), PERMANOVA, LOO 1-NN and
# the group-mean morph of the two named species.
#   fdaqc template configs/examples/kew_leaves_template.yaml --threads 2 --out runs/kew_template
# With the all-pairs D of `fdaqc run configs/experiments/kew_leaves_analysis.yaml --out
# runs/kew_leaves_analysis`, add
#   --set template.compare=runs/kew_leaves_analysis/matrices/d_combined_best_beta.csv
# for the rank correlation of the template dissimilarity with it. Paths in this file are
# relative to it; a relative path given with --set is read from the current folder.
task: template
dataset:
  manifest: ../../data/kew_leaves/manifest.csv
  n_samples: 200
  loading:
    # Opening by 3 px removes the thin petioles: at 200 samples their two sides would cross.
    image: {open_radius: 3}
registrar: {type: shift_sparse_dp}
mesher: {type: distmesh}
beltrami_solver: {type: lbs_cholmod}
overlap_corrector: {type: truncate_smooth}
clusterer: {type: gen_communities}
template:
  beta: 0.5
  components: 10
  groups: [Betula_Pendula, Castanea_Sativa]
