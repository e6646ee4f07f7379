#pragma once
// The `area_change` metric, the worked example of docs/extending.md ("Walk-through: a metric"):
// how much a map changes area, a directed dissimilarity that is 0 for an area-preserving map.
// It is the whole plugin — one file plus one line in plugins/register_builtin.cpp — and, being
// registered, it is a named entry of every pair and map record: it gets a matrix in an analysis,
// can be fused into D(β) (`analysis.fuse`), tabulated by an ablation and printed by
// `fdaqc map --json`.
#include <cmath>
#include <string>

#include "fdaqc/config/fields.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/interfaces/metric.h"

namespace fdaqc {

class AreaChangeMetric : public Metric {
 public:
  struct Options {
    /// total: |log(mapped area / source area)| of the whole shape; faces: the source-area
    /// weighted mean of |log(face area ratio)|, the local growth the morph's Δ_A shows
    /// (paper §3.2), which is large even when growth and shrinkage balance out.
    std::string reduce = "total";
    template <class V>
    void visit(V& v) {
      v.choice("reduce", reduce, "total: whole-shape |log area ratio|; faces: mean per face",
               {"total", "faces"});
    }
  };

  explicit AreaChangeMetric(const Options& options) : options_(options) {}

  /// Needs map.mapped with one row per source vertex (InputError otherwise). SolverError if an
  /// area is non-positive or non-finite (a degenerate source face, or a flipped face with
  /// reduce: faces), so a NaN is never returned.
  double evaluate(const PairOutcome& pair) const override {
    const TriMesh& mesh = pair.source_mesh;
    if (pair.map.mapped.rows() != mesh.n_vertices())
      throw InputError("area_change: " + pair.source.id + " -> " + pair.target.id + ": map has " +
                       std::to_string(pair.map.mapped.rows()) + " vertices, the mesh " +
                       std::to_string(mesh.n_vertices()));
    double before = 0.0, after = 0.0, weighted = 0.0;
    for (Eigen::Index f = 0; f < mesh.n_faces(); ++f) {
      const double a = face_area(mesh.vertices, mesh, f);
      const double b = face_area(pair.map.mapped, mesh, f);
      if (!(a > 0.0) || !std::isfinite(b) || (options_.reduce == "faces" && !(b > 0.0)))
        fail(pair, "face " + std::to_string(f) + " has a non-positive or non-finite area");
      before += a;
      after += b;
      if (options_.reduce == "faces") weighted += a * std::abs(std::log(b / a));
    }
    if (!(before > 0.0) || !(after > 0.0)) fail(pair, "the total area is not positive");
    return options_.reduce == "faces" ? weighted / before : std::abs(std::log(after / before));
  }

 private:
  // Signed area of face f of `mesh` with vertex positions `p` (#V by 2).
  static double face_area(const Points2& p, const TriMesh& mesh, Eigen::Index f) {
    const Eigen::Vector2d a = p.row(mesh.faces(f, 0));
    const Eigen::Vector2d b = p.row(mesh.faces(f, 1));
    const Eigen::Vector2d c = p.row(mesh.faces(f, 2));
    return 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
  }
  [[noreturn]] static void fail(const PairOutcome& pair, const std::string& what) {
    throw SolverError("area_change: " + pair.source.id + " -> " + pair.target.id + ": " + what);
  }

  Options options_;
};

}  // namespace fdaqc
