# 51 Austrian honey bee forewings digitised in tpsDig (data/bee_wings_tps): 36 points each,
# 19 fixed landmarks and sliding semilandmarks along the margin, no OUTLINES= block. The
# outline is made of the points the author slides along the margin, in order (geomorph's
# sliders c(1, 20:23) and c(23:36, 12), here 0-based): landmark 1 -> 20 ... 36 -> 12, closed
# along the costal margin through landmark 2, which lies on it (on or up to 0.09 mm outside the
# straight edge 12 -> 1 in 43 of the 51 wings). The 16 landmarks that are not outline points
# (vein junctions) pin the quasi-conformal maps.
#   fdaqc run configs/examples/forewing_tps_analysis.yaml --out runs/forewings
# Groups (label): Graz 2011, Graz 2009, Wien 2009, Frohnleiten 2009; the manifest's site and
# year columns are covariates (set dataset.label_column: site to test the sites instead).
# Paths are relative to this file.
task: analyze
dataset:
  manifest: ../../data/bee_wings_tps/manifest.csv
  n_samples: 200
  outline: {from_landmarks: [0, 19-35, 11, 1]}
registrar: {type: shift_sparse_dp}
mesher: {type: distmesh}
beltrami_solver: {type: lbs_cholmod}
# overlap_corrector: the default, laplacian_smooth (docs/qc.md "The default corrector");
# `--set preset=paper` runs the paper's truncate_smooth loop on the uniform mesh.
clusterer: {type: spectral, params: {k: 4}}
analysis:
  permutations: 999
  figures: true
