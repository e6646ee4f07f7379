# A 4-variant ablation on tiny_map.yaml (seconds): registrar x overlap corrector.
#   fdaqc ablate configs/experiments/ablation_tiny.yaml --out runs/ablation_tiny
base: tiny_map.yaml
grid:
  registrar.type: [full_dp, shift_sparse_dp]
  overlap_corrector.type: [truncate_smooth, none]
metrics: [d_fda, d_qc, flipped_faces, iterations, branch]
plot: {metric: d_fda}
