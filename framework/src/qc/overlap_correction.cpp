// The shared overlap-correction loop (paper §3.1, overlap correction; docs/qc.md "Overlap
// correction"). The μ-update is the strategy's; this file owns the solves, the flipped count,
// the stall test, the untangling and fallback stages, the branch and the status.
#include "fdaqc/qc/overlap_correction.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/geometry.h"
#include "fdaqc/qc/beltrami.h"
#include "fdaqc/qc/feasibility.h"

namespace fdaqc {

Points2 stacked_targets(const MapConstraints& c) {
  if (static_cast<Eigen::Index>(c.boundary_vertices.size()) != c.boundary_targets.rows())
    throw InputError("MapConstraints: " + std::to_string(c.boundary_vertices.size()) +
                     " boundary vertices but " + std::to_string(c.boundary_targets.rows()) +
                     " boundary targets");
  if (static_cast<Eigen::Index>(c.landmark_vertices.size()) != c.landmark_targets.rows())
    throw InputError("MapConstraints: " + std::to_string(c.landmark_vertices.size()) +
                     " landmark vertices but " + std::to_string(c.landmark_targets.rows()) +
                     " landmark targets");
  Points2 v(c.boundary_targets.rows() + c.landmark_targets.rows(), 2);
  v.topRows(c.boundary_targets.rows()) = c.boundary_targets;
  v.bottomRows(c.landmark_targets.rows()) = c.landmark_targets;
  if (!v.allFinite()) throw InputError("MapConstraints: a target is not finite");
  return v;
}

void summarize_map(const MapConstraints& c, LbsSystems& systems, MapResult& r,
                   bool check_boundary) {
  const TriMesh& mesh = systems.mesh();
  beltrami_coefficient(systems.gradients(), mesh.faces, r.mapped, r.mu);
  const BeltramiStats s = beltrami_stats(r.mu);
  r.flipped_faces = s.flipped;
  r.max_abs_mu = s.max_abs;
  r.mean_abs_mu = s.mean_abs;
  r.landmark_residuals.resize(static_cast<Eigen::Index>(c.landmark_vertices.size()));
  for (size_t k = 0; k < c.landmark_vertices.size(); ++k) {
    const auto ki = static_cast<Eigen::Index>(k);
    r.landmark_residuals[ki] =
        (r.mapped.row(c.landmark_vertices[k]) - c.landmark_targets.row(ki)).norm();
  }
  if (!check_boundary) return;
  const std::vector<int>& loop =
      mesh.boundary_loop.empty() ? c.boundary_vertices : mesh.boundary_loop;
  Points2 image(static_cast<Eigen::Index>(loop.size()), 2);
  for (size_t k = 0; k < loop.size(); ++k)
    image.row(static_cast<Eigen::Index>(k)) = r.mapped.row(loop[k]);
  r.boundary_in_order = is_simple_ccw_polygon(image);
}

namespace {

CorrectionIteration log_entry(int iteration, const MapResult& r) {
  CorrectionIteration e;
  e.iteration = iteration;
  e.flipped_faces = r.flipped_faces;
  e.mean_abs_mu = r.mean_abs_mu;
  e.max_abs_mu = r.max_abs_mu;
  return e;
}

// The strategy's contract (interfaces/correction_strategy.h): #F finite coefficients with
// |μ| < 1, so that the next Beltrami system stays elliptic (paper §3.1).
void check_proposal(const BeltramiField& mu, Eigen::Index n_faces, const std::string& name,
                    int iteration) {
  const std::string where = name + ": the mu proposed after iteration " + std::to_string(iteration);
  if (mu.size() != n_faces)
    throw InputError(where + " has " + std::to_string(mu.size()) + " coefficients for " +
                     std::to_string(n_faces) + " faces");
  for (Eigen::Index t = 0; t < mu.size(); ++t)
    if (is_flipped(mu[t]))  // |μ| < 1 exactly as the solvers check it, hypot only near 1
      throw InputError(where + " is not finite with |mu| < 1 at face " + std::to_string(t));
}

// One call of correct_overlaps(): the map so far and the μ of its last solve.
class CorrectionRun {
 public:
  CorrectionRun(const MapConstraints& c, LbsSystems& systems, const CorrectionStrategy& strategy,
                const CorrectionLoop& loop)
      : c_(c),
        systems_(systems),
        strategy_(strategy),
        loop_(loop),
        values_(stacked_targets(c)),
        mu_solve_(BeltramiField::Zero(systems.mesh().n_faces())) {
    // Every solve (hard or boundary-only) puts the boundary vertices at their targets, so the
    // image of the boundary loop, and whether it is a simple CCW polygon, is that of the first
    // solve when the loop consists of boundary vertices (docs/qc.md "Overlap correction").
    const std::vector<int>& loop_vertices = systems.mesh().boundary_loop;
    std::vector<char> is_boundary(static_cast<size_t>(systems.mesh().n_vertices()), 0);
    for (int v : c.boundary_vertices) is_boundary[static_cast<size_t>(v)] = 1;
    boundary_fixed_ = !loop_vertices.empty() || !c.boundary_vertices.empty();
    for (int v : loop_vertices)
      if (v < 0 || v >= systems.mesh().n_vertices() || !is_boundary[static_cast<size_t>(v)])
        boundary_fixed_ = false;
  }

  MapResult run() {
    BeltramiSystem& hard = systems_.hard();
    solve(hard, values_, 0);
    if (r_.flipped_faces == 0) {
      r_.branch = "no_overlap";
    } else if (loop_.max_iterations <= 0 && !loop_.soft_fallback) {
      r_.branch = "none";
    } else if (loop_.infeasibility_test && hard_infeasible()) {
      // No hard re-solve or untangling can remove the certified flips: relax the landmarks at
      // once if that can help, else report the map as it is.
      if (loop_.soft_fallback && !c_.landmark_vertices.empty() && !boundary_infeasible() &&
          fallback())
        r_.branch = "fallback_soft_landmarks";
      else
        r_.branch = "infeasible";
    } else {
      iterate(hard);
      if (untangle())
        r_.branch = "untangled";
      else if (r_.flipped_faces == 0)
        r_.branch = "corrected";
      else if (loop_.soft_fallback && !c_.landmark_vertices.empty() && fallback())
        r_.branch = "fallback_soft_landmarks";
      else
        r_.branch = "cap";
    }
    finish();
    return std::move(r_);
  }

 private:
  // Solves with mu_solve_, measures the map and logs it as `iteration`.
  void solve(BeltramiSystem& system, const Points2& values, int iteration) {
    if (system.solve(mu_solve_, values, r_.mapped) != Status::kSuccess) converged_ = false;
    const bool check_boundary = !boundary_fixed_ || r_.log.empty();
    summarize_map(c_, systems_, r_, check_boundary);
    r_.log.push_back(log_entry(iteration, r_));
  }

  // The certificate of qc/feasibility.h with every hard constraint (boundary and landmarks)
  // held where the μ = 0 map puts it.
  bool hard_infeasible() {
    std::vector<int> fixed = c_.boundary_vertices;
    fixed.insert(fixed.end(), c_.landmark_vertices.begin(), c_.landmark_vertices.end());
    certificate_ = find_infeasible_faces(systems_.mesh(), fixed, r_.mapped);
    return certificate_.any();
  }

  // The same with the boundary alone (what the soft-landmark fallback keeps).
  bool boundary_infeasible() const {
    return find_infeasible_faces(systems_.mesh(), c_.boundary_vertices, r_.mapped).any();
  }

  // Asks the strategy for the next μ; on a proposal it becomes mu_solve_.
  bool propose(bool fallback) {
    const CorrectionState state{systems_.mesh(),  r_.mapped,     r_.mu,   mu_solve_,
                                r_.flipped_faces, r_.iterations, fallback};
    if (!strategy_.propose(state, proposal_)) return false;
    check_proposal(proposal_, systems_.mesh().n_faces(), loop_.name, r_.iterations);
    mu_solve_.swap(proposal_);
    return true;
  }

  // Hard re-solves until no face is flipped, the cap, the strategy is done or a stall.
  void iterate(BeltramiSystem& hard) {
    int fewest = r_.flipped_faces;
    int since_fewer = 0;
    for (int it = 1; it <= loop_.max_iterations && r_.flipped_faces > 0; ++it) {
      if (!propose(false)) break;  // the strategy has nothing more to try
      solve(hard, values_, it);
      r_.iterations = it;
      if (r_.flipped_faces < fewest) {
        fewest = r_.flipped_faces;
        since_fewer = 0;
      } else if (loop_.stall_iterations > 0 && ++since_fewer >= loop_.stall_iterations) {
        break;  // stalled: leave the rest to untangling or the fallback
      }
    }
  }

  // Local untangling with every constraint fixed; kept only if it removes every overlap.
  bool untangle() {
    if (r_.flipped_faces == 0 || loop_.untangle_rounds <= 0) return false;
    std::vector<int> fixed = c_.boundary_vertices;
    fixed.insert(fixed.end(), c_.landmark_vertices.begin(), c_.landmark_vertices.end());
    Points2 candidate = r_.mapped;
    if (untangle_flipped_faces(systems_.mesh(), fixed, loop_.untangle_rounds, candidate) != 0)
      return false;
    MapResult u = r_;
    u.mapped = candidate;
    summarize_map(c_, systems_, u);
    if (u.flipped_faces != 0) return false;
    r_ = std::move(u);
    r_.log.push_back(log_entry(r_.iterations + 1, r_));
    return true;
  }

  // Paper §3.1: relax to soft landmarks (boundary-only solve) with the strategy's μ from the
  // last landmark-matching map. False if the strategy proposes none.
  bool fallback() {
    if (!propose(true)) return false;
    solve(systems_.boundary_only(), c_.boundary_targets, r_.iterations + 1);
    return true;
  }

  // Status and the one-line message.
  void finish() {
    std::ostringstream m;
    m << loop_.name << ": " << r_.branch << " after " << r_.iterations << " iteration(s), "
      << r_.flipped_faces << " flipped face(s)";
    if (r_.branch == "infeasible") {
      r_.status = Status::kInfeasible;
      m << ": no bijective map keeps the constraints (";
      if (!certificate_.vertices.empty())
        m << certificate_.vertices.size() << " free vertex(es) with every neighbour constrained "
          << "and no valid position, e.g. vertex " << certificate_.vertices.front();
      if (!certificate_.vertices.empty() && !certificate_.pinned_faces.empty()) m << "; ";
      if (!certificate_.pinned_faces.empty())
        m << certificate_.pinned_faces.size() << " face(s) with three constrained corners "
          << "mapped clockwise, e.g. face " << certificate_.pinned_faces.front();
      m << ")";
    } else if (r_.branch == "fallback_soft_landmarks") {
      r_.status = Status::kFallback;
      const Eigen::VectorXd& res = r_.landmark_residuals;
      m << ", landmark residual max " << (res.size() ? res.maxCoeff() : 0.0) << " mean "
        << (res.size() ? res.mean() : 0.0);
    } else if (r_.flipped_faces > 0) {
      r_.status = Status::kNoConvergence;
    }
    if (!r_.boundary_in_order) m << ", boundary image not a simple CCW loop";
    if (!converged_) {
      if (r_.status == Status::kSuccess) r_.status = Status::kNoConvergence;
      m << ", an iterative solve did not reach its tolerance";
    }
    r_.message = m.str();
  }

  const MapConstraints& c_;
  LbsSystems& systems_;
  const CorrectionStrategy& strategy_;
  const CorrectionLoop& loop_;
  const Points2 values_;
  BeltramiField mu_solve_;  // the μ of the last solve
  BeltramiField proposal_;
  MapResult r_;
  InfeasibleFaces certificate_;
  bool converged_ = true;
  bool boundary_fixed_ = false;  // the boundary loop is made of constrained vertices
};

}  // namespace

MapResult correct_overlaps(const MapConstraints& c, LbsSystems& systems,
                           const CorrectionStrategy& strategy, const CorrectionLoop& loop) {
  if (c.boundary_vertices != systems.boundary_vertices() ||
      c.landmark_vertices != systems.landmark_vertices())
    throw InputError(
        "correct_overlaps: the constraints' vertex sets differ from the prepared "
        "LbsSystems' (boundary then landmark vertices must match)");
  return CorrectionRun(c, systems, strategy, loop).run();
}

}  // namespace fdaqc
