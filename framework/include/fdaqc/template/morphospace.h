#pragma once
// The morphospace of a template analysis (docs/template.md): principal components of the
// specimens' tangent coordinates at the template.
//   boundary: the shooting vectors v_i at the mean (template/karcher_mean.h), as vectors of 2N
//             reals scaled by 1/sqrt(N) so that the Euclidean product is the SRVF product
//             <v, w> = (1/N) Σ v_k·w_k (tangent PCA, as fdasrsf's curve PCA);
//   interior: μ_i of the map template → specimen as 2 reals (Re μ, Im μ) per template face,
//             scaled by sqrt(a_f / A) (a_f the face's area, A the template's area) so that the
//             squared norm is the area-weighted mean of |μ|²;
//   joint:    [sqrt(β)·b / s_b, sqrt(1−β)·m / s_m], each block divided by the square root of its
//             total variance s² so that β weighs the boundary against the interior as D(β) does
//             (paper §3.3, eq. beta_distance; docs/method.md §7).
#include <complex>
#include <vector>

#include <Eigen/Core>

#include "fdaqc/core/beltrami_field.h"
#include "fdaqc/core/types.h"
#include "fdaqc/template/template_maps.h"

namespace fdaqc {

/// Principal components of a data matrix (rows = observations).
struct Pca {
  Eigen::VectorXd center;    ///< #p column means
  Eigen::MatrixXd scores;    ///< #n by k: (x_i − center)·loading_j
  Eigen::MatrixXd loadings;  ///< #p by k: unit columns, sign fixed so the largest |score| of each
                             ///< component is positive
  Eigen::VectorXd variance;  ///< #k: score variances (divisor n − 1), decreasing
  Eigen::VectorXd ratio;     ///< #k: variance / total variance
  double total_variance = 0.0;  ///< Σ over all p columns (divisor n − 1)
};

/// PCA of `x` (#n by p, n ≥ 2, finite) through the eigen-decomposition of the n × n Gram matrix
/// of the centred data: at most min(max_components, n − 1) components, those with a variance
/// above 1e-12·total. Throws InputError for n < 2 or a non-finite entry.
Pca principal_components(const Eigen::MatrixXd& x, int max_components);

/// horizontal_parts() is declared in template/karcher_mean.h.

struct MorphospaceOptions {
  double beta = 0.5;        ///< boundary weight of the joint PCA, in [0, 1]
  int max_components = 10;  ///< components kept per PCA
  int vertical_modes = -1;  ///< Fourier modes of horizontal_parts() (-1 = N/4, 0 = no projection)
  void validate() const;    ///< InputError naming template.beta / template.components
};

struct Morphospace {
  double beta = 0.5;
  int n_samples = 0;                ///< N of the boundary block (2N columns)
  int n_faces = 0;                  ///< F of the interior block (2F columns)
  Eigen::VectorXd face_weights;     ///< #F: sqrt(a_f / A)
  Eigen::MatrixXd boundary_coords;  ///< #n by 2N (x_0..x_{N-1}, y_0..y_{N-1}) / sqrt(N)
  Eigen::MatrixXd interior_coords;  ///< #n by 2F (Re μ_f ..., Im μ_f ...) · face_weights
  double boundary_scale = 1.0;      ///< s_b (1 when the block has no variance)
  double interior_scale = 1.0;      ///< s_m
  Eigen::MatrixXd joint_coords;     ///< #n by 2N + 2F
  Pca boundary, interior, joint;

  /// Euclidean distances between the rows of joint_coords (#n by n): the template-based
  /// dissimilarity, a stand-in for the all-pairs D(β).
  Eigen::MatrixXd joint_distances() const;
};

/// The three PCAs of the specimens' template maps (same order as `maps`). Throws InputError for
/// fewer than 2 maps or bad options.
Morphospace build_morphospace(const CollectionTemplate& tmpl, const std::vector<TemplateMap>& maps,
                              const MorphospaceOptions& options);

/// A point of the morphospace as a shape: boundary tangent vector at the mean and μ per face.
struct MorphPoint {
  Points2 velocity;  ///< #N by 2, pre-shape units
  BeltramiField mu;  ///< #F
};

/// The point with joint coordinates `coords` (#2N + 2F). With β = 0 (β = 1) the joint
/// coordinates hold no boundary (interior) information: that part is the collection's mean.
MorphPoint morph_point(const Morphospace& space, const Eigen::VectorXd& coords);
/// The collection mean moved by `sd` standard deviations along joint component `pc` (0-based;
/// InputError if out of range).
MorphPoint along_component(const Morphospace& space, int pc, double sd);
/// The mean of the rows `members` of joint_coords (InputError if empty or out of range).
MorphPoint group_mean(const Morphospace& space, const std::vector<int>& members);

/// A morphospace point drawn as a shape on the template mesh.
struct ReconstructedShape {
  Points2 boundary;  ///< #N by 2 collection coordinates: exp map of the velocity at the mean
  Points2 vertices;  ///< #V by 2: LBS on the template with μ (|μ| truncated to 0.9) and `boundary`
  BeltramiField mu;   ///< the μ solved with
  Points2 landmarks;  ///< #L by 2: the images of the template's landmark vertices
  int truncated_faces = 0;
  Status status = Status::kSuccess;
};

/// Boundary by the exponential map at the mean (scaled to the collection's mean size and
/// position), interior by the boundary-only LBS on the template mesh with the point's μ (the μ
/// carries the landmarks, as in the morph, docs/method.md §6). `systems` = make_lbs_systems of
/// tmpl.shape. Throws SolverError if the closure projection fails.
ReconstructedShape reconstruct_shape(const CollectionTemplate& tmpl, const MorphPoint& point,
                                     LbsSystems& systems);

}  // namespace fdaqc
