# Solver ablation on the paper's Acer palmatum pair (leaf_mapping_acer.yaml): registrar x
# Beltrami solver x overlap corrector x DP neighbourhood M = 54 variants, each in its own run
# folder; one table (ablation.csv, ablation.md) of d_FDA, d_QC, flipped faces, corrector
# iterations and times, and figures/ablation.png.
#   fdaqc ablate configs/experiments/ablation_acer_solvers.yaml --out runs/ablation_acer_solvers
# Figures per variant are switched off to keep the run short; --resume continues a killed run.
base: leaf_mapping_acer.yaml
set: [map.figures=false, map.meshes=false]
grid:
  registrar.type: [full_dp, shift_sparse_dp, ceres_continuous]
  beltrami_solver.type: [lbs_cholmod, lbs_iterative]
  overlap_corrector.type: [truncate_smooth, truncate_only, none]
  registrar.params.max_step: [4, 7, 10]
metrics: [d_fda, d_qc, max_abs_mu, flipped_faces, iterations, branch, registration_ms, map_ms]
plot: {metric: d_fda}
