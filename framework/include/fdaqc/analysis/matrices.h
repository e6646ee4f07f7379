#pragma once
// Labelled square matrices of a collection and the matrix steps of docs/method.md §7 / paper
// §3.3.2: symmetrise (average of the two directions), robust normalisation (median of the positive
// off-diagonal entries), the fused D(β) = β D̃_FDA + (1-β) D̃_QC, and CSV files whose row and
// column names are the specimen ids (docs/method.md §8).
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace fdaqc::analysis {

/// A square matrix whose rows and columns are the specimens `ids`, in order.
struct LabelledMatrix {
  std::vector<std::string> ids;  ///< #n specimen ids (row and column names)
  Eigen::MatrixXd values;        ///< #n by n

  Eigen::Index size() const { return values.rows(); }
};

/// Throws InputError "<what>: entry (i,j) is NaN/inf" for the first non-finite entry of `m`
/// (row-major scan; indices 0-based). Any shape.
void require_finite(const Eigen::MatrixXd& m, const std::string& what);

/// Checks that `d` is a dissimilarity matrix: square (#n by n, n ≥ 1), finite, non-negative,
/// symmetric and with a zero diagonal, each up to 1e-12·max(1, max|d|). Throws InputError
/// naming `what`, the rule and the first offending entry (i,j).
void require_dissimilarity(const Eigen::MatrixXd& d, const std::string& what);

/// (M + Mᵀ)/2 of a square directed matrix (#n by n), diagonal set to 0 (docs/method.md §7:
/// "symmetrise by averaging the two directions"; the diagonal of a pairwise run is never computed).
/// Throws InputError if not square or if an off-diagonal entry is non-finite (names i,j).
Eigen::MatrixXd symmetrise(const Eigen::MatrixXd& directed);

/// Median of the strictly positive off-diagonal entries of `d` (#n by n), each unordered pair
/// counted once (upper triangle). Throws InputError if `d` is not square, has a non-finite
/// entry, or has no positive off-diagonal entry (then no scale exists).
double robust_scale(const Eigen::MatrixXd& d);

/// d / robust_scale(d) (docs/method.md §7). Same preconditions and errors as robust_scale().
Eigen::MatrixXd robust_normalise(const Eigen::MatrixXd& d);

/// D(β) = β·fda + (1-β)·qc (paper eq. beta_distance). Both #n by n and finite, β ∈ [0,1];
/// InputError otherwise.
Eigen::MatrixXd fuse(const Eigen::MatrixXd& fda_normalised, const Eigen::MatrixXd& qc_normalised,
                     double beta);

/// Writes `m` as CSV: header "id,<id_0>,...,<id_n-1>", then one row "<id_i>,v_i0,...", values
/// with 17 significant digits; ids containing ',', '"' or line breaks are quoted (RFC 4180).
/// Atomic: written to a temporary file in the same folder, then renamed over `path`.
/// Throws InputError if ids.size() != rows or the matrix is not square or has a non-finite
/// entry; IOError if the file cannot be written.
void write_matrix_csv(const LabelledMatrix& m, const std::filesystem::path& path);

/// Reads a file written by write_matrix_csv(). Throws IOError (file, line) if it cannot be
/// read or parsed, or if the row names differ from the column names; InputError for a
/// non-finite value (names the entry i,j). "nan"/"inf" are therefore never accepted.
LabelledMatrix read_matrix_csv(const std::filesystem::path& path);

}  // namespace fdaqc::analysis
