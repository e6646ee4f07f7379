// `fdaqc cluster` end to end: labelled matrices with known groups in, the files of an analysis
// run out (docs/analysis.md); on an analysis run's own matrices it reproduces the run's
// clusters and scores byte for byte.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "fdaqc/analysis/matrices.h"
#include "fdaqc/analysis/scores.h"
#include "fdaqc/io/csv.h"
#include "test_support.h"

using Catch::Matchers::Contains;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

// Specimens on a line: x_i plus a deterministic jitter per pair; the boundary matrix uses
// |x_i - x_j|, the interior one the same positions with another jitter (so the two terms agree
// on the groups but are not the same matrix).
struct Collection {
  std::vector<std::string> ids, labels;
  std::vector<double> x;
};

Eigen::MatrixXd line_matrix(const Collection& c, int salt) {
  const int n = int(c.x.size());
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double jitter = 0.02 * (((i * 7 + j * 13 + salt * 5) % 11) / 10.0 - 0.5);
      d(i, j) = d(j, i) = std::abs(c.x[i] - c.x[j]) + 0.05 + jitter;
    }
  return d;
}

// Groups of the given sizes, group g at position 10·g (well separated) or spread as given.
Collection groups(const std::vector<int>& sizes, double spacing, double spread) {
  Collection c;
  for (size_t g = 0; g < sizes.size(); ++g)
    for (int k = 0; k < sizes[g]; ++k) {
      c.ids.push_back("g" + std::to_string(g) + "-" + std::to_string(k));
      c.labels.push_back("group" + std::to_string(g));
      c.x.push_back(spacing * double(g) + spread * double(k) / double(sizes[g]));
    }
  return c;
}

void write_inputs(const Collection& c, const std::filesystem::path& dir) {
  fdaqc::analysis::write_matrix_csv({c.ids, line_matrix(c, 1)}, dir / "boundary.csv");
  fdaqc::analysis::write_matrix_csv({c.ids, line_matrix(c, 2)}, dir / "interior.csv");
  std::ofstream out(dir / "labels.csv");
  out << "id,label\n";
  for (size_t k = 0; k < c.ids.size(); ++k) out << c.ids[k] << "," << c.labels[k] << "\n";
}

fdaqc::io::CsvTable table(const std::filesystem::path& p) {
  return fdaqc::io::read_csv(p, fdaqc::io::CsvHeader::kYes);
}

double score(const std::filesystem::path& dir, const std::string& column) {
  const auto t = table(dir / "scores.csv");
  REQUIRE(t.rows.size() == 1);
  const int c = t.column(column);
  REQUIRE(c >= 0);
  double v = 0;
  REQUIRE(fdaqc::io::parse_number(t.rows[0].fields[c], v));
  return v;
}

// ARI of clusters.csv against the labels in it.
double clusters_ari(const std::filesystem::path& dir) {
  const auto t = table(dir / "clusters.csv");
  std::vector<std::string> labels;
  std::vector<int> clusters;
  for (const auto& r : t.rows) {
    labels.push_back(r.fields[t.column("label")]);
    clusters.push_back(std::stoi(r.fields[t.column("cluster")]));
  }
  return fdaqc::analysis::adjusted_rand_index(fdaqc::analysis::encode_labels(labels), clusters);
}

fdaqc::test::CliRun cluster(const std::filesystem::path& in, const std::filesystem::path& out,
                            const std::string& extra = "") {
  return fdaqc::test::run_cli("cluster " + q(in / "boundary.csv") + " " + q(in / "interior.csv") +
                              " --labels " + q(in / "labels.csv") + " --out " + q(out) + " " +
                              extra);
}

}  // namespace

TEST_CASE("fdaqc cluster: 4 x 12 separated groups are recovered by every clusterer",
          "[e2e][cluster]") {
  fdaqc::test::TempDir tmp("cluster_4x12");
  write_inputs(groups({12, 12, 12, 12}, 10.0, 1.0), tmp.path());
  for (const char* type : {"gen_communities", "spectral"}) {
    SECTION(type) {
      const auto out = tmp.path() / type;
      const auto r = cluster(tmp.path(), out,
                             std::string("--set clusterer.type=") + type +
                                 (std::string(type) == "spectral" ? " clusterer.params.k=4" : ""));
      INFO(r.output);
      REQUIRE(r.exit_code == 0);
      for (const char* f : {"beta_sweep.csv", "clusters.csv", "scores.csv", "permanova.csv",
                            "mds.csv", "matrices/boundary.csv", "matrices/interior_normalised.csv",
                            "matrices/d_combined_best_beta.csv", "figures/mds.png",
                            "figures/beta_sweep.svg", "config.resolved.yaml", "provenance.json"})
        CHECK(std::filesystem::exists(out / f));
      CHECK(score(out, "ari") == 1.0);
      CHECK(score(out, "n_clusters") == 4);
      CHECK(clusters_ari(out) == 1.0);
      // Both terms separate the groups: every β recovers them, the tie rule picks β = 0, and
      // the honest scores agree with the in-sample one.
      CHECK(score(out, "beta_star") == 0.0);
      CHECK(score(out, "silhouette_ari") == 1.0);
      CHECK(score(out, "nested_loo_accuracy") == 1.0);
      CHECK(score(out, "nested_loo_ari") == 1.0);
      CHECK(score(out, "loo_1nn") == 1.0);
      const auto sweep = table(out / "beta_sweep.csv");
      CHECK(sweep.rows.size() == 101);
      if (std::string(type) == "gen_communities") {
        // Four cliques of 12: 4·66 edges, no isolated node, 4 components.
        CHECK(score(out, "graph_edges") == 264);
        CHECK(score(out, "graph_isolated") == 0);
        CHECK(score(out, "graph_components") == 4);
        CHECK(sweep.rows[0].fields[sweep.column("threshold_passes")] == "2");
      }
    }
  }
}

TEST_CASE("fdaqc cluster on an analysis run's own matrices reproduces it byte for byte",
          "[e2e][cluster]") {
  using fdaqc::test::run_cli;
  fdaqc::test::TempDir tmp("cluster_repro");
  const auto images = fdaqc::test::source_path("data/mpeg7/images");
  {
    std::ofstream m(tmp.path() / "manifest.csv"), l(tmp.path() / "labels.csv");
    m << "id,outline,label\n";
    l << "id,label\n";
    for (const char* cls : {"Bone", "Heart", "apple"})
      for (int k = 1; k <= 2; ++k) {
        const std::string id = std::string(cls) + "-" + std::to_string(k);
        m << id << "," << (images / (id + ".png")).string() << "," << cls << "\n";
        l << id << "," << cls << "\n";
      }
    std::ofstream c(tmp.path() / "run.yaml");
    c << "task: analyze\ndataset: {manifest: " << (tmp.path() / "manifest.csv").string()
      << ", n_samples: 64}\nanalysis: {permutations: 99}\n";
  }
  const auto run = tmp.path() / "run", again = tmp.path() / "again";
  auto r = run_cli("analyze " + q(tmp.path() / "run.yaml") + " --threads 2 --out " + q(run));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  r = run_cli("cluster " + q(run / "matrices/d_fda.csv") + " " + q(run / "matrices/d_qc.csv") +
              " --labels " + q(tmp.path() / "labels.csv") + " --config " +
              q(tmp.path() / "run.yaml") + " --pairs " + q(run / "pairs.csv") + " --out " +
              q(again));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (const char* f : {"clusters.csv", "scores.csv", "beta_sweep.csv", "permanova.csv", "mds.csv",
                        "matrices/d_fda.csv", "matrices/d_qc_normalised.csv",
                        "matrices/d_combined_best_beta.csv"}) {
    INFO(f);
    CHECK(slurp(again / f) == slurp(run / f));
  }
  // Without the pairs table the flags are unknown, and scores.csv says so.
  r = run_cli("cluster " + q(run / "matrices/d_fda.csv") + " " + q(run / "matrices/d_qc.csv") +
              " --labels " + q(tmp.path() / "labels.csv") + " --out " + q(tmp.path() / "nopairs"));
  REQUIRE(r.exit_code == 0);
  const auto t = table(tmp.path() / "nopairs/scores.csv");
  CHECK(t.rows[0].fields[t.column("non_bijective_maps")] == "unknown");
}
