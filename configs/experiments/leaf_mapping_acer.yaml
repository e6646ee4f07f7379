# The paper's leaf-mapping experiment (§4.1, "Mapping a pair of Acer palmatum leaf shapes"):
# elastic boundary registration of two Japanese maple leaves (panel a: correspondence lines),
# the source mesh and its FDA-QC image on the target (panel b), and |mu| per face (panel c).
#   fdaqc run configs/experiments/leaf_mapping_acer.yaml --out runs/leaf_mapping_acer
# Writes figures/correspondence.png (a), figures/map.png (b, c), summary.json (d_FDA, d_QC,
# flipped faces, iterations), meshes (PLY with |mu| per face, OBJ), mu.csv, correspondence.csv.
# Paths are relative to this file.
task: map
dataset:
  manifest: ../../data/kew_leaves/manifest.csv
  n_samples: 200
  loading:
    # As in configs/examples/kew_leaves_analysis.yaml: opening by 3 px removes thin petioles,
    # whose two sides would cross at 200 samples.
    image: {open_radius: 3}
map:
  source: Acer_Palmatum_27    # ids of the manifest
  target: Acer_Palmatum_118
registrar: {type: shift_sparse_dp}
mesher: {type: distmesh}        # the paper's mesher
beltrami_solver: {type: lbs_cholmod}
# overlap_corrector: the default, laplacian_smooth (docs/qc.md "The default corrector");
# `--set preset=paper` runs the paper's truncate_smooth loop on the uniform mesh.
