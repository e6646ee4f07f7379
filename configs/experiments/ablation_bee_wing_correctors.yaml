# Overlap-corrector ablation on a bee wing pair whose mu = 0 map folds a face with the landmarks
# hard (in the bee wing analysis, AT-0001-031-003682-L -> AT-0009-156-003665-L needs 2
# truncate_smooth iterations):
# corrector x Beltrami solver x landmarks as hard constraints or not = 16 variants.
#   fdaqc ablate configs/experiments/ablation_bee_wing_correctors.yaml --out runs/ablation_bee_wing_correctors
base: bee_wing_mapping.yaml
set: [map.target=AT-0009-156-003665-L, map.figures=false, map.meshes=false]
grid:
  overlap_corrector.type: [truncate_smooth, laplacian_smooth, truncate_only, none]
  beltrami_solver.type: [lbs_cholmod, lbs_iterative]
  dataset.use_landmarks: [true, false]
metrics: [d_qc, max_abs_mu, flipped_faces, bijective, iterations, branch, landmark_residual_max,
          landmark_residual_mean, map_ms]
plot: {metric: flipped_faces}
