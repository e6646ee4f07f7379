# The paper's honey bee experiment (§4.3): pairwise FDA-QC maps of the shipped Apis mellifera
# forewings with the 19 IdentiFly vein landmarks as hard interior constraints, D_FDA and D_QC,
# the beta sweep (paper Table 1), GEN communities at beta*, the MDS embedding (paper Fig. bee
# MDS) and a PERMANOVA of the labels. Labels = country: 23 Austrian (AT) and 5 Spanish (ES)
# wings, 756 ordered maps. The paper used 4 x 12 wings from AT, HR, MD and SI (16 landmarks);
# only AT and ES images are shipped (see docs/experiments.md).
#   fdaqc run configs/experiments/bee_wings_analysis.yaml --out runs/bee_wings_analysis
# Paths are relative to this file.
task: analyze
dataset:
  manifest: ../../data/bee_wings/manifest.csv
  n_samples: 200
  use_landmarks: true
  loading:
    image: {preset: bee_wing}   # light-grey wing on a lighter background (docs/data.md)
registrar: {type: shift_sparse_dp}
mesher: {type: distmesh}
beltrami_solver: {type: lbs_cholmod}
# overlap_corrector: the default, laplacian_smooth (docs/qc.md "The default corrector");
# `--set preset=paper` runs the paper's truncate_smooth loop on the uniform mesh.
clusterer: {type: gen_communities}
metrics:
  - {type: landmark_residual}
  - {type: teichmuller_mean}
analysis:
  permutations: 999
