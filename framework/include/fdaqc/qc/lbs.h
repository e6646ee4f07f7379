#pragma once
// Linear Beltrami Solver assembly (docs/method.md §5; paper §2.2 eq. lbs, Lam & Lui 2014). The map
// f = u + iv with Beltrami coefficient μ solves ∇·(A_μ∇u) = 0, ∇·(A_μ∇v) = 0 with
//   A_μ = [[α1, α2], [α2, α3]],  μ = ρ + iτ,
//   α1 = ((ρ-1)² + τ²)/(1-|μ|²),  α2 = -2τ/(1-|μ|²),  α3 = ((ρ+1)² + τ²)/(1-|μ|²).
// Discretised as the P1 stiffness K_ab = Σ_T |T| ∇φ_a·A_μ(T)∇φ_b on the source mesh; μ = 0 gives
// the cotangent Laplacian. Dirichlet vertices (boundary + landmarks) are eliminated
// symmetrically: K_II x_I = -K_IC g_C, so the reduced matrix K_II is SPD.
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "fdaqc/core/beltrami_field.h"
#include "fdaqc/core/tri_mesh.h"
#include "fdaqc/mesh/geometry.h"

namespace fdaqc {

/// The symmetric tensor A_μ (det = 1) of one face. Needs |μ| < 1.
struct BeltramiTensor {
  double a1 = 1.0, a2 = 0.0, a3 = 1.0;
};
BeltramiTensor beltrami_tensor(const Complex& mu);

/// Full LBS stiffness matrix (#V by #V, symmetric PSD) for μ (#F, |μ| < 1). Throws InputError
/// for a wrong size, |μ| ≥ 1 or a non-finite μ, or a zero-area source face.
Eigen::SparseMatrix<double> lbs_stiffness(const TriMesh& mesh, const BeltramiField& mu);

/// The cotangent Laplacian (#V by #V, positive semidefinite: K_ii = Σ_j w_ij, K_ij = -w_ij,
/// w_ij = (cot α_ij + cot β_ij)/2). Independent of lbs_stiffness, used to test it.
Eigen::SparseMatrix<double> cotangent_laplacian(const TriMesh& mesh);

/// Throws InputError naming the first face with |μ| ≥ 1 or non-finite μ, or a size mismatch.
void check_beltrami_field(const BeltramiField& mu, Eigen::Index n_faces, const char* who);

/// Throws InputError unless `constrained` holds at least 3 distinct vertex indices in
/// [0, n_vertices) and leaves at least one free vertex.
void check_constrained_vertices(const std::vector<int>& constrained, Eigen::Index n_vertices,
                                const char* who);

/// Reduced LBS system for one mesh and one constrained set: the sparsity pattern (of K_II and
/// K_IC) is built once in the constructor; refill() rewrites the values in place for a new μ
/// (no allocation). Free vertices are numbered in increasing vertex order, or in a given order
/// (a direct solver's fill-reducing ordering, so that K_II is stored already permuted).
class LbsAssembly {
 public:
  /// `constrained`: #C distinct vertex indices (boundary first, then landmarks, by convention).
  /// `free_order`: empty (free vertices in increasing vertex order) or a permutation p of
  /// 0..#I-1: row/column k of K_II (and row k of K_IC, rhs and the solution) is then free vertex
  /// p[k] of the increasing order. Each entry is accumulated over the faces in face order, and
  /// with a `free_order` both triangles hold the values of the upper triangle (i ≤ j) of the
  /// increasing numbering, so a solver reading either triangle sees exactly the numbers it
  /// would read in the upper triangle without the permutation. Throws InputError for bad indices, a
  /// zero-area face or a `free_order` that is not such a permutation. The mesh is not referenced
  /// later.
  LbsAssembly(const TriMesh& mesh, const std::vector<int>& constrained,
              const std::vector<int>& free_order = {});

  /// Rewrites the values of K_II and K_IC for μ (#F). Throws InputError (check_beltrami_field).
  void refill(const BeltramiField& mu);
  /// Sets μ = 0 (the cotangent Laplacian).
  void refill_zero();

  /// K_II, #I by #I, both triangles stored (column-major, compressed, sorted indices).
  const Eigen::SparseMatrix<double>& reduced_matrix() const { return kii_; }
  Eigen::SparseMatrix<double>& reduced_matrix() { return kii_; }
  /// K_IC, #I by #C (columns in the order of `constrained`).
  const Eigen::SparseMatrix<double>& coupling_matrix() const { return kic_; }
  /// Mutable values (the pattern must not change): lets a solver that caches several μ restore
  /// the K_IC values of the factor it uses.
  Eigen::SparseMatrix<double>& coupling_matrix() { return kic_; }

  /// rhs = -K_IC g (#I by 2) for the constrained values g (#C by 2). Throws InputError on a
  /// size mismatch or non-finite values. rhs must already be #I by 2 to avoid allocation.
  void right_hand_side(const Points2& constrained_values,
                       Eigen::Matrix<double, Eigen::Dynamic, 2>& rhs) const;

  /// mapped (#V by 2) from the free solution (#I by 2) and the constrained values (#C by 2).
  void scatter(const Eigen::Matrix<double, Eigen::Dynamic, 2>& free_solution,
               const Points2& constrained_values, Points2& mapped) const;

  Eigen::Index n_vertices() const { return n_vertices_; }
  Eigen::Index n_faces() const { return faces_.rows(); }
  Eigen::Index n_free() const { return static_cast<Eigen::Index>(free_.size()); }
  Eigen::Index n_constrained() const { return static_cast<Eigen::Index>(constrained_.size()); }
  const std::vector<int>& free_vertices() const { return free_; }
  const std::vector<int>& constrained_vertices() const { return constrained_; }

 private:
  /// Zeroes the values and accumulates the element matrices of tensor(t) (no allocation).
  template <class TensorOf>
  void fill(TensorOf tensor);

  Eigen::Index n_vertices_ = 0;
  Eigen::Matrix<int, Eigen::Dynamic, 3> faces_;
  FaceGradients gradients_;  ///< #F by 6
  Eigen::VectorXd areas_;    ///< #F, > 0 for CCW faces (|T| is used)
  std::vector<int> constrained_;
  std::vector<int> free_;
  /// #F by 9: destination of K_ab (a*3+b): ≥ 0 index into kii_ values, ≤ -2 index -(d+2)
  /// into kic_ values, -1 none (constrained row).
  Eigen::Matrix<int, Eigen::Dynamic, 9> dest_;
  /// With a free_order: #F·9 element entries (a*3+b or b*3+a) each K_II destination takes, so
  /// that both triangles hold the unpermuted upper triangle's values; empty otherwise.
  std::vector<unsigned char> take_;
  Eigen::SparseMatrix<double> kii_;
  Eigen::SparseMatrix<double> kic_;
};

}  // namespace fdaqc
