#pragma once
// Example metric plugin from docs/extending.md: |log(area of the image / area of the source)|,
// a directed dissimilarity that is 0 for area-preserving maps. tests/unit/registry/
// test_extending.cpp builds it, registers it and runs it, so this example cannot rot.
#include <cmath>

#include "fdaqc/core/errors.h"
#include "fdaqc/interfaces/metric.h"

namespace example {

class AreaChangeMetric : public fdaqc::Metric {
 public:
  struct Options {
    bool absolute = true;  // report |log ratio| (a dissimilarity) rather than the signed log
    template <class V>
    void visit(V& v) {
      v.field("absolute", absolute, "report |log(area ratio)| instead of the signed log");
    }
  };

  explicit AreaChangeMetric(const Options& options) : options_(options) {}

  double evaluate(const fdaqc::PairOutcome& pair) const override {
    const double before = total_area(pair.source_mesh.vertices, pair.source_mesh);
    const double after = total_area(pair.map.mapped, pair.source_mesh);
    if (!(before > 0.0) || !(after > 0.0) || !std::isfinite(after))
      throw fdaqc::SolverError("area_change: non-positive or non-finite area for " +
                               pair.source.id + " -> " + pair.target.id);
    const double log_ratio = std::log(after / before);
    return options_.absolute ? std::abs(log_ratio) : log_ratio;
  }

 private:
  // Sum of signed triangle areas of `positions` over the faces of `mesh` (#V by 2 positions).
  static double total_area(const fdaqc::Points2& positions, const fdaqc::TriMesh& mesh) {
    double area = 0.0;
    for (Eigen::Index f = 0; f < mesh.n_faces(); ++f) {
      const Eigen::Vector2d a = positions.row(mesh.faces(f, 0));
      const Eigen::Vector2d b = positions.row(mesh.faces(f, 1));
      const Eigen::Vector2d c = positions.row(mesh.faces(f, 2));
      area += 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    }
    return area;
  }

  Options options_;
};

}  // namespace example
