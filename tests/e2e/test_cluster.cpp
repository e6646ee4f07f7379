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

TEST_CASE("fdaqc cluster: 23 + 5 groups and overlapping groups", "[e2e][cluster]") {
  fdaqc::test::TempDir tmp("cluster_groups");
  SECTION("23 + 5 separated: k = 2 recovers them; GEN's communities never mix them") {
    write_inputs(groups({23, 5}, 10.0, 1.0), tmp.path());
    const auto spectral = tmp.path() / "spectral", gen = tmp.path() / "gen";
    auto r =
        cluster(tmp.path(), spectral,
                "--set clusterer.type=spectral clusterer.params.k=2 analysis.permutations=999");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(score(spectral, "ari") == 1.0);
    CHECK(score(spectral, "nested_loo_accuracy") == 1.0);
    r = cluster(tmp.path(), gen);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    // Every community lies inside one group, so purity, the nested leave-one-out labels (majority
    // of the specimen's community) and 1-NN are all right, whatever the number of communities.
    CHECK(score(gen, "purity") == 1.0);
    CHECK(score(gen, "nested_loo_accuracy") == 1.0);
    CHECK(score(gen, "loo_1nn") == 1.0);
    // PERMANOVA: no relabelling of 999 reaches the observed F (p = 1/1000).
    const auto perm = table(spectral / "permanova.csv");
    REQUIRE(perm.rows.size() == 3);
    CHECK(perm.rows[0].fields[perm.column("p_value")] == "0.001");
  }
  SECTION("overlapping groups: no clusterer recovers them") {
    // Group 0 on [0, 1.5), group 1 on [1, 2.5): four specimens of each share the overlap.
    write_inputs(groups({12, 12}, 1.0, 1.5), tmp.path());
    for (const char* type : {"gen_communities", "spectral"}) {
      const auto out = tmp.path() / type;
      const auto r = cluster(tmp.path(), out,
                             std::string("--set clusterer.type=") + type +
                                 (std::string(type) == "spectral" ? " clusterer.params.k=2" : ""));
      INFO(type << "\n" << r.output);
      REQUIRE(r.exit_code == 0);
      CHECK(score(out, "ari") < 0.9);
      CHECK(score(out, "purity") < 1.0);
      CHECK(score(out, "loo_1nn") < 1.0);
      // β* is the row of the largest ARI.
      const auto sweep = table(out / "beta_sweep.csv");
      double best = -1;
      for (const auto& row : sweep.rows) best = std::max(best, std::stod(row.fields[3]));
      CHECK(score(out, "ari") == best);
    }
  }
}

TEST_CASE("fdaqc cluster: one matrix, bad input, non-bijective maps, a nearly empty graph",
          "[e2e][cluster]") {
  using fdaqc::test::run_cli;
  fdaqc::test::TempDir tmp("cluster_cases");
  const Collection c = groups({12, 12, 12, 12}, 10.0, 1.0);
  write_inputs(c, tmp.path());

  SECTION("one matrix is clustered as it is") {
    const auto out = tmp.path() / "one";
    const auto r = run_cli("cluster " + q(tmp.path() / "boundary.csv") + " --labels " +
                           q(tmp.path() / "labels.csv") + " --out " + q(out));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(table(out / "beta_sweep.csv").rows.size() == 1);
    CHECK(score(out, "beta_star") == 1.0);
    CHECK(score(out, "ari") == 1.0);
    CHECK(table(out / "permanova.csv").rows.size() == 1);
    CHECK_FALSE(std::filesystem::exists(out / "matrices/boundary_normalised.csv"));
    // D(β*) is the symmetrised input itself.
    CHECK(slurp(out / "matrices/d_combined_best_beta.csv") == slurp(out / "matrices/boundary.csv"));
  }

  SECTION("bad input is an error naming the file and the specimen") {
    {
      std::ofstream l(tmp.path() / "short_labels.csv");
      l << "id,label\ng0-0,group0\n";
    }
    auto r = run_cli("cluster " + q(tmp.path() / "boundary.csv") + " --labels " +
                     q(tmp.path() / "short_labels.csv") + " --out " + q(tmp.path() / "bad"));
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Contains("short_labels.csv") && Contains("no label for specimen 'g0-1'"));
    Collection fewer = c;
    fewer.ids.pop_back();
    fewer.labels.pop_back();
    fewer.x.pop_back();
    fdaqc::analysis::write_matrix_csv({fewer.ids, line_matrix(fewer, 2)}, tmp.path() / "small.csv");
    r = run_cli("cluster " + q(tmp.path() / "boundary.csv") + " " + q(tmp.path() / "small.csv") +
                " --labels " + q(tmp.path() / "labels.csv") + " --out " + q(tmp.path() / "bad2"));
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Contains("small.csv") && Contains("47 specimens"));
  }

  SECTION("non-bijective maps: keep warns, exclude drops specimens, fail stops") {
    {
      std::ofstream p(tmp.path() / "pairs.csv");
      p << "i,j,source,target,flipped_faces\n"
        << "0,1,g0-0,g0-1,3\n1,0,g0-1,g0-0,1\n12,24,g1-0,g2-0,2\n0,2,g0-0,g0-2,0\n";
    }
    const std::string pairs = " --pairs " + q(tmp.path() / "pairs.csv");
    const auto keep = tmp.path() / "keep", exclude = tmp.path() / "exclude";
    auto r = cluster(tmp.path(), keep, pairs);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.output, Contains("warning: 3 of 2256 maps kept flipped faces"));
    CHECK_THAT(slurp(keep / "warnings.txt"), Contains("3 of 2256 maps kept flipped faces"));
    CHECK(score(keep, "non_bijective_maps") == 3);
    CHECK(table(keep / "clusters.csv").rows.size() == 48);
    // Flagged pairs {g0-0, g0-1} and {g1-0, g2-0}: the first specimen of each goes.
    r = cluster(tmp.path(), exclude, pairs + " --set analysis.non_bijective=exclude");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const auto t = table(exclude / "scores.csv");
    CHECK(t.rows[0].fields[t.column("excluded_specimens")] == "g0-0;g1-0");
    const auto clusters = table(exclude / "clusters.csv");
    CHECK(clusters.rows.size() == 46);
    CHECK(clusters.rows[0].fields[1] == "g0-1");
    CHECK(score(exclude, "ari") == 1.0);
    r = cluster(tmp.path(), tmp.path() / "fail", pairs + " --set analysis.non_bijective=fail");
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.output, Contains("analysis.non_bijective = fail") && Contains("g0-0 -> g0-1"));
  }

  SECTION("a nearly empty thresholded graph is a warning that says what to try") {
    // 28 points drawn from a 50-dimensional standard normal: the distances concentrate, the
    // adaptive thresholding keeps few edges and leaves many nodes isolated (as on the shipped
    // bee wings).
    const int n = 28, dims = 50;
    std::uint64_t state = 12345;
    auto uniform = [&] {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      return (double((state >> 11) & ((1ull << 53) - 1)) + 0.5) / double(1ull << 53);
    };
    std::vector<std::vector<double>> p(n, std::vector<double>(dims));
    for (auto& row : p)
      for (auto& v : row) v = std::sqrt(-2 * std::log(uniform())) * std::cos(2 * M_PI * uniform());
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
    std::vector<std::string> ids, labels;
    for (int i = 0; i < n; ++i) {
      ids.push_back("s" + std::to_string(i));
      labels.push_back(i < 23 ? "A" : "B");
      for (int j = 0; j < n; ++j) {
        double s = 0;
        for (int k = 0; k < dims; ++k) s += (p[i][k] - p[j][k]) * (p[i][k] - p[j][k]);
        d(i, j) = std::sqrt(s);
      }
    }
    const auto dir = tmp.path() / "sparse";
    std::filesystem::create_directories(dir);
    fdaqc::analysis::write_matrix_csv({ids, d}, dir / "boundary.csv");
    fdaqc::analysis::write_matrix_csv({ids, d}, dir / "interior.csv");
    {
      std::ofstream l(dir / "labels.csv");
      l << "id,label\n";
      for (int i = 0; i < n; ++i) l << ids[i] << "," << labels[i] << "\n";
    }
    auto r = cluster(dir, dir / "gen", "--set analysis.nested_loo=false");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.output, Contains("nearly empty") && Contains("clusterer.params.graph.lambda") &&
                             Contains("clusterer.type=spectral"));
    CHECK_THAT(slurp(dir / "gen/warnings.txt"), Contains("nearly empty"));
    const double isolated = score(dir / "gen", "graph_isolated");
    const double edges = score(dir / "gen", "graph_edges");
    CHECK((4 * isolated >= n || 2 * edges < n));
    // The advice works here: with λ = 0 the graph is no longer nearly empty.
    r = cluster(dir, dir / "lambda0",
                "--set analysis.nested_loo=false clusterer.params.graph.lambda=0");
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.output, !Contains("nearly empty"));
    CHECK(score(dir / "lambda0", "graph_isolated") == 0);
  }
}
