// The shared overlap-correction loop with hand-made strategies (qc/overlap_correction.h,
// interfaces/correction_strategy.h; paper §3.1, docs/qc.md "Overlap correction"): what the
// loop decides (stall, cap, fallback, "none", contract checks) independent of any μ-update.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "fdaqc/core/errors.h"
#include "fdaqc/mesh/primitives.h"
#include "fdaqc/qc/beltrami.h"
#include "fdaqc/qc/overlap_correction.h"
#include "plugins/overlap/damped_truncation.h"
#include "plugins/overlap/truncate_smooth.h"
#include "plugins/register_builtin.h"
#include "test_support.h"

using namespace fdaqc;

namespace {

// Unit disk, identity boundary; landmark A at (0.2, 0) pulled to (0.75, 0) across landmark B at
// (0.5, 0), held at (0.45, 0.02): the μ = 0 map folds around B (as in the conformance suite).
struct Folding {
  TriMesh mesh;
  MapConstraints c;
  Folding() {
    mesh = disk_mesh(8);
    mesh.landmark_vertices = {nearest_vertex(mesh, Vec2(0.2, 0.0)),
                              nearest_vertex(mesh, Vec2(0.5, 0.0))};
    c.boundary_vertices = mesh.boundary_loop;
    c.boundary_targets.resize(static_cast<Eigen::Index>(c.boundary_vertices.size()), 2);
    for (size_t k = 0; k < c.boundary_vertices.size(); ++k)
      c.boundary_targets.row(static_cast<Eigen::Index>(k)) =
          mesh.vertices.row(c.boundary_vertices[k]);
    c.landmark_vertices = mesh.landmark_vertices;
    c.landmark_targets.resize(2, 2);
    c.landmark_targets << 0.75, 0.0, 0.45, 0.02;
  }
};

// A strategy from a function; `seen` records every state it was shown (tests only: the
// strategies of plugins keep no state).
class Scripted final : public CorrectionStrategy {
 public:
  using Step = std::function<bool(const CorrectionState&, BeltramiField&)>;
  explicit Scripted(Step step) : step_(std::move(step)) {}
  bool propose(const CorrectionState& s, BeltramiField& next) const override {
    seen.push_back({s.iteration, s.flipped_faces, s.fallback, s.solved_mu});
    return step_(s, next);
  }
  struct Seen {
    int iteration, flipped;
    bool fallback;
    BeltramiField solved_mu;
  };
  mutable std::vector<Seen> seen;

 private:
  Step step_;
};

bool same_mu(const CorrectionState& s, BeltramiField& next) {
  next = s.solved_mu;
  return true;
}

MapResult run(const Folding& p, const CorrectionStrategy& strategy, const CorrectionLoop& loop) {
  static const auto solver = builtin_registries().beltrami_solvers.create("lbs_cholmod");
  LbsSystems systems(p.mesh, *solver, p.c.boundary_vertices, p.c.landmark_vertices);
  return correct_overlaps(p.c, systems, strategy, loop);
}

}  // namespace

TEST_CASE("the loop re-solves until the cap or a stall when the flips never fall",
          "[qc][overlap]") {
  const Folding p;
  const Scripted strategy(same_mu);  // μ = 0 again: the same folded map every time
  CorrectionLoop loop;
  loop.max_iterations = 4;
  loop.soft_fallback = false;
  loop.name = "scripted";
  const MapResult capped = run(p, strategy, loop);
  REQUIRE(capped.log[0].flipped_faces > 0);
  CHECK(capped.branch == "cap");
  CHECK(capped.status == Status::kNoConvergence);
  CHECK(capped.iterations == 4);
  REQUIRE(capped.log.size() == 5);
  for (const auto& e : capped.log) CHECK(e.flipped_faces == capped.log[0].flipped_faces);
  CHECK(capped.message.rfind("scripted: cap after 4 iteration(s)", 0) == 0);

  loop.stall_iterations = 2;  // the count has not fallen for 2 re-solves: stop after the second
  const MapResult stalled = run(p, strategy, loop);
  CHECK(stalled.branch == "cap");
  CHECK(stalled.iterations == 2);
  CHECK(stalled.log.size() == 3);
}

TEST_CASE("the strategy sees every map of the loop and the mu of its solve", "[qc][overlap]") {
  const Folding p;
  const MeanAbsTruncation truncation(MeanAbsTruncation::Options{});
  const Scripted strategy(
      [&](const CorrectionState& s, BeltramiField& next) { return truncation.propose(s, next); });
  CorrectionLoop loop;
  loop.max_iterations = 3;
  loop.soft_fallback = false;
  const MapResult r = run(p, strategy, loop);
  REQUIRE(r.iterations >= 1);
  REQUIRE(strategy.seen.size() == static_cast<size_t>(r.iterations));
  const BeltramiField mu0 = BeltramiField::Zero(p.mesh.n_faces());
  CHECK(strategy.seen[0].solved_mu == mu0);
  for (size_t k = 0; k < strategy.seen.size(); ++k) {
    CHECK(strategy.seen[k].iteration == static_cast<int>(k));
    CHECK(strategy.seen[k].flipped == r.log[k].flipped_faces);
    CHECK(!strategy.seen[k].fallback);
    if (k > 0) CHECK(strategy.seen[k].solved_mu.cwiseAbs().maxCoeff() < 1.0);
  }
}

TEST_CASE("a strategy that is done ends the loop; its fallback proposal is used alone",
          "[qc][overlap]") {
  const Folding p;
  CorrectionLoop loop;
  loop.max_iterations = 10;
  const Scripted done([](const CorrectionState&, BeltramiField&) { return false; });
  const MapResult cap = run(p, done, loop);
  CHECK(cap.branch == "cap");  // no μ for the fallback either
  CHECK(cap.iterations == 0);
  CHECK(cap.log.size() == 1);
  CHECK(done.seen.size() == 2);  // iteration 1 and the fallback
  CHECK(done.seen.back().fallback);

  const Scripted fallback_only(
      [](const CorrectionState& s, BeltramiField& next) { return s.fallback && same_mu(s, next); });
  const MapResult soft = run(p, fallback_only, loop);
  CHECK(soft.branch == "fallback_soft_landmarks");
  CHECK(soft.status == Status::kFallback);
  CHECK(soft.iterations == 0);
  REQUIRE(soft.log.size() == 2);
  CHECK(soft.log[1].iteration == 1);
  CHECK(soft.landmark_residuals.maxCoeff() > 0.01);  // landmarks no longer imposed

  loop.max_iterations = 0;
  loop.soft_fallback = false;
  const Scripted never([](const CorrectionState&, BeltramiField&) { return false; });
  const MapResult none = run(p, never, loop);
  CHECK(none.branch == "none");
  CHECK(never.seen.empty());
  CHECK(none.flipped_faces == none.log[0].flipped_faces);
}

TEST_CASE("the loop refuses a proposal that breaks the strategy contract", "[qc][overlap]") {
  const Folding p;
  CorrectionLoop loop;
  loop.name = "broken";
  const Eigen::Index nf = p.mesh.n_faces();
  const Scripted short_field([](const CorrectionState&, BeltramiField& next) {
    next = BeltramiField::Zero(3);
    return true;
  });
  CHECK_THROWS_WITH(run(p, short_field, loop),
                    Catch::Contains("broken") && Catch::Contains("3 coefficients for"));
  const Scripted unit([nf](const CorrectionState&, BeltramiField& next) {
    next = BeltramiField::Zero(nf);
    next[7] = Complex(0.0, 1.0);  // |μ| = 1: the Beltrami system is no longer elliptic
    return true;
  });
  CHECK_THROWS_WITH(run(p, unit, loop), Catch::Contains("|mu| < 1 at face 7"));
  const Scripted nan([nf](const CorrectionState&, BeltramiField& next) {
    next = BeltramiField::Zero(nf);
    next[2] = Complex(std::numeric_limits<double>::quiet_NaN(), 0.0);
    return true;
  });
  CHECK_THROWS_WITH(run(p, nan, loop), Catch::Contains("at face 2"));
}

TEST_CASE("damped_truncation blends with the last solve's mu; weight 1 is truncate_smooth",
          "[qc][overlap]") {
  const Folding p;
  const auto solver = builtin_registries().beltrami_solvers.create("lbs_cholmod");
  LbsSystems systems(p.mesh, *solver, p.c.boundary_vertices, p.c.landmark_vertices);
  MapResult harmonic;
  BeltramiField zero = BeltramiField::Zero(p.mesh.n_faces());
  REQUIRE(systems.hard().solve(zero, stacked_targets(p.c), harmonic.mapped) == Status::kSuccess);
  summarize_map(p.c, systems, harmonic);
  REQUIRE(harmonic.flipped_faces > 0);

  const MeanAbsTruncation paper(MeanAbsTruncation::Options{});
  DampedTruncation::Options o;
  o.weight = 0.25;
  const DampedTruncation damped(o);
  BeltramiField from_paper, from_damped;
  const BeltramiField solved = BeltramiField::Constant(p.mesh.n_faces(), Complex(0.2, -0.1));
  const CorrectionState s{p.mesh, harmonic.mapped, harmonic.mu, solved, harmonic.flipped_faces, 3,
                          false};
  REQUIRE(paper.propose(s, from_paper));
  REQUIRE(damped.propose(s, from_damped));
  CHECK((from_damped - (0.75 * solved + 0.25 * from_paper)).cwiseAbs().maxCoeff() < 1e-15);

  o.weight = 1.0;
  const auto with_weight_1 = StrategyCorrector<DampedTruncation>(o).correct(p.c, systems);
  const auto reference = StrategyCorrector<MeanAbsTruncation>({}).correct(p.c, systems);
  CHECK(with_weight_1.branch == reference.branch);
  CHECK(with_weight_1.iterations == reference.iterations);
  CHECK(with_weight_1.mean_abs_mu == reference.mean_abs_mu);
  CHECK((with_weight_1.mapped - reference.mapped).cwiseAbs().maxCoeff() == 0.0);

  o.weight = 0.0;  // ω = 0 would never leave the harmonic map: refused
  CHECK_THROWS_AS(DampedTruncation(o), ConfigError);
}

TEST_CASE("the corrector walk-through of docs/extending.md shows the shipped file", "[qc][docs]") {
  auto read = [](const std::string& relative) {
    std::ifstream in(test::source_path(relative));
    REQUIRE(in);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  const std::string doc = read("docs/extending.md");
  const std::string code = read("plugins/overlap/damped_truncation.h");
  const size_t begin = doc.find("   class DampedTruncation final");
  REQUIRE(begin != std::string::npos);
  const size_t end = doc.find("   ```", begin);
  REQUIRE(end != std::string::npos);
  // Every line of the doc's code block, without its three-space list indent, is a line of the
  // header, in the same order.
  std::istringstream lines(doc.substr(begin, end - begin));
  size_t at = 0;
  int n = 0;
  for (std::string line; std::getline(lines, line); ++n) {
    const std::string stripped = line.size() >= 3 ? line.substr(3) : std::string();
    INFO("doc line: " << line);
    const size_t found = code.find(stripped + "\n", at);
    REQUIRE(found != std::string::npos);
    at = found + stripped.size();
  }
  CHECK(n > 20);
}
