#pragma once
// The metric plugins of docs/method.md §7 (one small class each; they share mu_checks.h):
//   d_fda              registration.distance (paper eq. dfda)
//   d_qc               d_QC = (1/|F|) Σ_T |μ(T)| over the source faces (paper eq. dqc_bee)
//   teichmuller_sup    ½ log K, K = (1+‖μ‖∞)/(1-‖μ‖∞)
//   teichmuller_mean   ½ log K, K built from mean|μ|
//   landmark_residual  max or mean of map.landmark_residuals (0 if there are none)
#include <string>

#include "fdaqc/config/fields.h"
#include "fdaqc/interfaces/metric.h"

namespace fdaqc {

class DFdaMetric : public Metric {
 public:
  struct Options {
    template <class V>
    void visit(V&) {}
  };
  explicit DFdaMetric(const Options&) {}
  /// SolverError if the distance is non-finite or negative.
  double evaluate(const PairOutcome& pair) const override;
};

class DQcMetric : public Metric {
 public:
  struct Options {
    template <class V>
    void visit(V&) {}
  };
  explicit DQcMetric(const Options&) {}
  /// d_qc(map.mu) (fdaqc/qc/beltrami.h): the same value as map.mean_abs_mu, flipped faces
  /// included with their |μ|. InputError if map.mu does not have one value per source face.
  double evaluate(const PairOutcome& pair) const override;
};

class TeichmullerSupMetric : public Metric {
 public:
  struct Options {
    template <class V>
    void visit(V&) {}
  };
  explicit TeichmullerSupMetric(const Options&) {}
  /// SolverError on a non-finite μ or any face with |μ| ≥ 1.
  double evaluate(const PairOutcome& pair) const override;
};

class TeichmullerMeanMetric : public Metric {
 public:
  struct Options {
    template <class V>
    void visit(V&) {}
  };
  explicit TeichmullerMeanMetric(const Options&) {}
  /// SolverError on a non-finite μ or any face with |μ| ≥ 1.
  double evaluate(const PairOutcome& pair) const override;
};

class LandmarkResidualMetric : public Metric {
 public:
  struct Options {
    /// How the per-landmark residuals |f(p_k) - target_k| are reduced.
    std::string reduce = "max";
    template <class V>
    void visit(V& v) {
      v.choice("reduce", reduce, "reduction of the landmark residuals", {"max", "mean"});
    }
  };
  explicit LandmarkResidualMetric(const Options& options);
  /// 0 if the map has no landmark; SolverError on a non-finite or negative residual.
  double evaluate(const PairOutcome& pair) const override;

 private:
  Options options_;
};

}  // namespace fdaqc
