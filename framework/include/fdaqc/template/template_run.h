#pragma once
// The `template` task (docs/template.md): `fdaqc template CONFIG` or `fdaqc run CONFIG` with
// `task: template`. Loads the collection, computes the elastic mean outline (with the mean
// landmark configuration), meshes it once, maps it onto every specimen with the configured
// plugins, builds the morphospace and its statistics, and writes into the run folder:
//   mean_outline.csv        x,y: the mean outline in the collection's mean size and position
//   mean_landmarks.csv      landmark,x,y (with landmarks)
//   karcher.csv             per round: iterations, gradient_norm (|v̄_h|), vertical_norm,
//                           cost, step, landmark_change, noise_floor
//   karcher_state.csv       x,y: the polygon the last mean was prepared from (--resume), with
//                           karcher_state.json and karcher_landmarks.csv
//   template_maps.journal.jsonl  the fingerprint header, then one record per finished map
//   template_mesh.ply       the template mesh, per face the mean |μ| over the specimens
//   specimens.csv           id, label, d_fda, d_qc, flipped faces, branch, status per map
//   mu.csv                  id, face, mu_re, mu_im: μ of every map on every template face
//   scores.csv              id, label, PC1..PCk of the joint PCA (scores_boundary.csv,
//                           scores_interior.csv: the boundary and interior PCAs)
//   variance.csv            pca, component, variance, ratio, cumulative
//   loadings_{boundary,interior,joint}.csv
//   d_template.csv          Euclidean distances of the joint tangent coordinates
//   statistics.csv          PERMANOVA, LOO 1-NN, clustering scores, rank correlation with an
//                           all-pairs D (template.compare)
//   group_means.csv         group, i, x, y: the outlines of the group means
//   figures/mean_shape, figures/morphospace, figures/pc_deformations, figures/group_growth
//   summary.json
#include <filesystem>
#include <string>

#include "fdaqc/config/run_config.h"
#include "fdaqc/pipeline/resolve.h"
#include "fdaqc/pipeline/run_folder.h"

namespace fdaqc {

/// What the task measured (also in summary.json).
struct TemplateSummary {
  int specimens = 0;
  int iterations = 0;
  bool converged = false;
  /// "converged" (|v̄_h| < tolerance), "noise_floor" (|v̄_h| within KarcherOptions::noise_factor
  /// of the registrations' noise floor), "stalled" (no step lowered the cost) or "max_iterations".
  std::string karcher_status;
  double gradient_norm = 0.0;
  double noise_floor = 0.0;  ///< KarcherMean::noise_floor
  double mean_d_fda = 0.0;
  double mean_d_qc = 0.0;
  int non_bijective_maps = 0;
  double joint_pc1_ratio = 0.0;
  double karcher_seconds = 0.0, maps_seconds = 0.0, total_seconds = 0.0;
};

/// Runs the task into `folder` with `threads` worker threads; `resume` continues the Karcher
/// iteration from the folder's karcher_state.csv and reuses the maps of its
/// template_maps.journal.jsonl (whose fingerprint must match: InputError naming the
/// differences otherwise). Throws ConfigError for a missing manifest or a
/// bad `template.groups`, InputError for an invalid specimen (named), IOError for unwritable files.
TemplateSummary run_template(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                             int threads, bool resume, RunFolder& folder);

/// Before `--resume` touches the run folder `dir`: loads the dataset and checks the fingerprint
/// of the folder's template maps journal against this config and dataset. Throws InputError
/// naming every difference, or when the folder has a Karcher state but no journal.
void check_template_resumable(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                              const std::filesystem::path& dir);

/// Spearman's rank correlation of the upper triangles (i < j) of two #n by n matrices (ties get
/// their mean rank). Throws InputError for different sizes or n < 3.
double spearman_upper(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b);

}  // namespace fdaqc
