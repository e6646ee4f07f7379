#pragma once
// Elliptic Fourier descriptors (Kuhl & Giardina 1982) as an outline source. A closed outline is
//
//   x(t) = a0 + Σ_{n=1..H} a_n cos(n t) + b_n sin(n t),
//   y(t) = c0 + Σ_{n=1..H} c_n cos(n t) + d_n sin(n t),     t ∈ [0, 2π),
//
// the form SHAPE and Momocs write (NEF files; Momocs' efourier_i). An EFD table is a CSV with a
// header `id,a1,b1,c1,d1,a2,...,dH` (optionally `a0,c0` for the constant terms, any column order,
// names case-insensitive), one outline per row, e.g. data/passiflora/efd_20harmonics.csv.
// Dataset manifests reference one row as `table.csv#id` (io/dataset.h): a CSV whose header has
// the a1,b1,c1,d1 columns is read as an EFD table instead of an outline CSV.
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fdaqc/core/closed_curve.h"
#include "fdaqc/core/types.h"

namespace fdaqc::io {

/// Points at which an outline is rebuilt from its descriptors before arc-length resampling. A
/// 20-harmonic outline sampled this densely differs from the smooth curve by < 1e-5 of its
/// size, far below the resampling step of any run (n_samples ≤ a few thousand).
inline constexpr int kEfdOutlinePoints = 2048;

/// One outline's descriptors.
struct EfdRecord {
  std::string id;
  Eigen::Matrix<double, Eigen::Dynamic, 4> harmonics;  ///< #H by 4: row n-1 = (a_n, b_n, c_n, d_n)
  Vec2 constant = Vec2::Zero();                        ///< (a0, c0)
  int line = 0;                                        ///< 1-based line in the table
};

/// True if the CSV file's header names the columns a1, b1, c1 and d1 (how dataset manifests
/// tell an EFD table from an outline CSV). Throws IOError if the file cannot be read.
bool is_efd_table(const std::filesystem::path& path);

/// Reads an EFD table. Harmonics must be 1..H without gaps, each with all four of a,b,c,d.
/// Throws IOError (unreadable file) or InputError naming the file and line for: no header, an
/// unknown column, a missing or duplicate coefficient column, a row with the wrong number of
/// fields, an empty or duplicate id, a value that is not a finite number, or no rows.
std::vector<EfdRecord> read_efd_table(const std::filesystem::path& path);

/// The outline of `record` at t_k = 2πk/n_points, k = 0..n_points-1 (#n_points by 2), in the
/// descriptors' own orientation (callers orient it CCW). Throws InputError for n_points < 3 or a
/// record without harmonics.
ClosedCurve efd_outline(const EfdRecord& record, int n_points = kEfdOutlinePoints);

}  // namespace fdaqc::io
