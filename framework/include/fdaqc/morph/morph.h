#pragma once
// FDA-QC shape morphing (paper §3.2, docs/method.md §6). Given the FDA-QC map f: M → N with
// Beltrami coefficient μ, the intermediate map f_τ solves the LBS
//
//   ∇·(A_{τμ} ∇u_τ) = 0,  ∇·(A_{τμ} ∇v_τ) = 0,   f_τ|∂M = γ_τ   (paper eq. lbs_tau),
//
// with γ_τ the SRVF geodesic boundary (morph/boundary_path.h) and no landmark constraints (the
// interpolated μ carries the landmarks along, paper §3.2.2). f_0 is the identity and f_1 = f: a
// P1 map with its own per-face μ satisfies the discrete LBS exactly at every interior vertex,
// landmark vertices included.
//
// Growth fields per step τ_k → τ_{k+1} and face T (paper §4.2, "temporal" figure): with J the
// Jacobian of f_{τ_{k+1}} ∘ f_{τ_k}⁻¹ on T (the affine map of triangle f_{τ_k}(T) onto
// f_{τ_{k+1}}(T)), the area change Δ_A = det J and the orientation change Δ_p = the angle of the
// rotation R of the polar decomposition J = R·S (S symmetric positive definite), in radians,
// counter-clockwise positive: Δ_p = atan2(J21 - J12, J11 + J22).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdaqc/core/beltrami_field.h"
#include "fdaqc/core/status.h"
#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/interfaces/overlap_corrector.h"
#include "fdaqc/morph/boundary_path.h"

namespace fdaqc {

struct MorphOptions {
  /// Number of steps K ≥ 1: frames at τ_k = k/K, k = 0..K, and K transitions.
  int steps = 5;
  /// μ of a map with flipped faces (|μ| ≥ 1 or non-finite) cannot be scaled to τ = 1; such
  /// faces are truncated to `truncate_to`·μ/|μ| (0 if non-finite), as the overlap corrector
  /// truncates (docs/method.md §5), and the morph reports status fallback: f_1 then differs from f.
  double truncate_to = 0.9;
  /// An intermediate frame f_τ (0 < τ < 1) solved with τμ can still fold a few faces where γ_τ
  /// turns sharply (a sinus apex growing in). Such frames get up to this many sweeps of
  /// untangle_flipped_faces (qc/overlap_correction.h) with the boundary fixed; their μ is then
  /// measured, not τμ exactly. 0 = off: the flipped faces are only reported.
  int untangle_rounds = 50;
  BoundaryPathOptions boundary;

  /// Throws InputError naming the field: steps < 1, truncate_to outside (0, 1),
  /// untangle_rounds < 0.
  void validate() const;
};

/// One frame f_τ of the morph.
struct MorphFrame {
  double tau = 0.0;
  Points2 boundary;         ///< #B by 2: γ_τ (the Dirichlet values, source sample order)
  Points2 vertices;         ///< #V by 2: f_τ of every source mesh vertex
  BeltramiField mu;         ///< #F: Beltrami coefficient of f_τ (≈ τμ)
  int flipped_faces = 0;    ///< faces of f_τ with |μ| ≥ 1 (inverted or degenerate)
  int untangled_faces = 0;  ///< faces the τμ solve flipped that untangling repaired (0 usually)
  bool boundary_in_order = true;  ///< γ_τ is a simple CCW polygon
  double area = 0.0;  ///< Σ signed face areas of f_τ (= shoelace area of γ_τ if no flips)
  int closure_iterations = 0;
  double closure_residual = 0.0;
  Status solve_status = Status::kSuccess;
};

/// The step τ_k → τ_{k+1}.
struct MorphTransition {
  int from = 0;                     ///< frame index k
  int to = 1;                       ///< frame index k+1
  Eigen::VectorXd area_change;      ///< #F: Δ_A = det J (NaN where f_{τ_k}(T) is degenerate)
  Eigen::VectorXd rotation_change;  ///< #F: Δ_p in (-π, π] (NaN where det J ≤ 0)
  int inverted_faces = 0;           ///< faces with det J ≤ 0 or non-finite
  /// Area-weighted mean of Δ_A with weights |f_{τ_k}(T)|: Σ |f_k(T)| Δ_A(T) / Σ |f_k(T)|; equals
  /// area(f_{k+1}) / area(f_k) when no face is inverted.
  double weighted_area_change = 0.0;
  /// Shoelace area of γ_{τ_{k+1}} over that of γ_{τ_k}: the area ratio of the step's outlines.
  double outline_area_ratio = 0.0;
  double mean_abs_rotation = 0.0;  ///< area-weighted mean |Δ_p| over non-inverted faces (rad)
};

struct MorphResult {
  std::vector<MorphFrame> frames;            ///< K+1 frames, τ_k = k/K
  std::vector<MorphTransition> transitions;  ///< K steps
  double geodesic_angle = 0.0;               ///< θ of the boundary path (rad)
  int truncated_faces = 0;           ///< faces of μ truncated (see MorphOptions::truncate_to)
  Status status = Status::kSuccess;  ///< fallback if μ was truncated; no_convergence if a
                                     ///< solve did not converge
  std::string message;

  /// No frame has a flipped face and every γ_τ is a simple CCW polygon.
  bool bijective() const;
};

/// Δ_A and Δ_p of the step `from` → `to` (both #V by 2 positions of the same mesh, faces #F by
/// 3). Throws InputError for size mismatches.
MorphTransition growth_fields(const Eigen::Matrix<int, Eigen::Dynamic, 3>& faces,
                              const Points2& from, const Points2& to);

/// The morph frames and transitions of a map with Beltrami coefficient `mu` (#F) on `mesh`
/// along `path`. `systems` must be the LbsSystems of `mesh` with mesh.boundary_loop as its
/// boundary vertices (make_lbs_systems); its boundary-only system is used (no landmarks). Throws
/// InputError for bad options or mismatched sizes (path size ≠ boundary loop size, μ size ≠ #F),
/// SolverError if a closure projection fails.
MorphResult morph_frames(const TriMesh& mesh, const BeltramiField& mu, const BoundaryPath& path,
                         LbsSystems& systems, const MorphOptions& options);

}  // namespace fdaqc
