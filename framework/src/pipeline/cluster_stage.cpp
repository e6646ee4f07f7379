#include "fdaqc/pipeline/cluster_stage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "fdaqc/analysis/beta_sweep.h"
#include "fdaqc/analysis/matrices.h"
#include "fdaqc/analysis/mds.h"
#include "fdaqc/analysis/permanova.h"
#include "fdaqc/analysis/scores.h"
#include "fdaqc/config/yaml_fields.h"
#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/io/csv.h"
#include "fdaqc/viz/figure.h"
#include "figure_style.h"

namespace fdaqc {

namespace {

std::string num(double x) { return config::shortest_double(x); }

Eigen::MatrixXd subset(const Eigen::MatrixXd& m, const std::vector<int>& keep) {
  if (m.size() == 0) return m;
  const Eigen::Index k = static_cast<Eigen::Index>(keep.size());
  Eigen::MatrixXd out(k, k);
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = 0; b < k; ++b) out(a, b) = m(keep[a], keep[b]);
  return out;
}

// The fewest specimens (greedy: most flagged pairs first, ties by index) whose removal leaves
// no pair with a non-bijective map in either direction.
std::vector<int> specimens_to_exclude(int n, const std::vector<std::pair<int, int>>& flagged) {
  std::set<std::pair<int, int>> pairs;
  for (auto [i, j] : flagged) pairs.insert({std::min(i, j), std::max(i, j)});
  std::vector<int> out;
  while (!pairs.empty()) {
    std::vector<int> count(static_cast<size_t>(n), 0);
    for (auto [i, j] : pairs) ++count[i], ++count[j];
    const int worst = int(std::max_element(count.begin(), count.end()) - count.begin());
    out.push_back(worst);
    for (auto it = pairs.begin(); it != pairs.end();)
      it = (it->first == worst || it->second == worst) ? pairs.erase(it) : std::next(it);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A graph is "nearly empty" when a quarter of the specimens are isolated or it has fewer edges
// than half the specimens: GEN then returns mostly singletons (docs/analysis.md).
bool nearly_empty(const GraphDiagnostics& g, int n) {
  return g.available && (4 * g.isolated >= n || 2 * g.edges < n);
}

// Convex hull (Andrew's monotone chain), counter-clockwise, without repeated points.
Points2 convex_hull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) {
    Points2 out(static_cast<Eigen::Index>(p.size()), 2);
    for (size_t k = 0; k < p.size(); ++k) out.row(k) = p[k].transpose();
    return out;
  }
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Vec2> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  Points2 out(static_cast<Eigen::Index>(h.size()), 2);
  for (size_t i = 0; i < h.size(); ++i) out.row(i) = h[i].transpose();
  return out;
}

void write_beta_figure(const analysis::BetaSweepResult& sweep, const std::string& title,
                       const std::filesystem::path& stem, const FiguresConfig& figures) {
  const Eigen::Index n = static_cast<Eigen::Index>(sweep.rows.size());
  Eigen::VectorXd beta(n), ari(n), nmi(n), pur(n), loo(n), sil(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& r = sweep.rows[static_cast<size_t>(k)];
    beta(k) = r.beta;
    ari(k) = r.ari;
    nmi(k) = r.nmi;
    pur(k) = r.purity;
    loo(k) = r.loo_1nn;
    sil(k) = r.silhouette;
  }
  viz::Figure fig(figure_options(figures, {.width = 900, .height = 520, .title = title}));
  viz::Panel& p = fig.panel(0);
  p.set_axes(true).set_grid(true).set_x_label("β (weight of the boundary term D_FDA)");
  const double lo = std::min({0.0, ari.minCoeff(), sil.minCoeff()}) - 0.02;
  // Headroom above the scores (all ≤ 1) for the β* and β_sil labels, so no curve runs under
  // them; ticks stop at 1.
  const double top = 1.0 + 0.2 * (1.0 - lo);
  p.set_y_label("score").set_x_range(0, 1).set_y_range(lo, top);
  std::vector<double> yt;
  std::vector<std::string> yl;
  for (double v : {-1.0, -0.8, -0.6, -0.4, -0.2, 0.0, 0.2, 0.4, 0.6, 0.8, 1.0})
    if (v >= lo) yt.push_back(v), yl.push_back(v == 0.0 ? "0" : format_fixed(v, 1));
  p.set_y_ticks(yt, yl);
  p.line(beta, ari, {.color = viz::category_color(0), .width = 2.0}, "ARI");
  p.line(beta, nmi, {.color = viz::category_color(1), .width = 2.0}, "NMI");
  p.line(beta, pur, {.color = viz::category_color(2), .width = 2.0}, "purity");
  p.line(beta, loo, {.color = viz::category_color(3), .width = 1.5, .dash = {4, 3}},
         "LOO 1-NN accuracy");
  p.line(beta, sil, {.color = viz::category_color(4), .width = 1.5, .dash = {2, 2}},
         "silhouette (label-free)");
  // The two labels sit on two rows of the headroom (β* above β_sil), kept inside the plot.
  auto label_at = [&](double x, double row, const std::string& text, const viz::RGBA& color) {
    p.text(Vec2(std::clamp(x, 0.07, 0.93), 1.0 + row * (top - 1.0)), text,
           {.color = color, .bold = true});
  };
  p.vline(sweep.best_beta, {.color = viz::colors::dark_grey, .dash = {5, 3}});
  label_at(sweep.best_beta, 0.75, "β* = " + format_fixed(sweep.best_beta, 2),
           viz::colors::dark_grey);
  const double bs = sweep.rows[static_cast<size_t>(sweep.best_silhouette)].beta;
  if (bs != sweep.best_beta) {
    p.vline(bs, {.color = viz::category_color(4), .dash = {2, 2}});
    label_at(bs, 0.38, "β_sil = " + format_fixed(bs, 2), viz::category_color(4));
  }
  p.set_legend(viz::LegendPosition::OutsideRight);
  save_figure(fig, stem, figures);
}

void write_mds_figure(const analysis::MdsResult& mds, const std::vector<std::string>& ids,
                      const std::vector<int>& labels, const std::vector<std::string>& label_names,
                      const std::vector<int>& clusters, const AnalysisOptions& options,
                      const std::string& title, const std::filesystem::path& stem,
                      const FiguresConfig& figures) {
  Points2 xy(mds.coordinates.rows(), 2);
  xy.col(0) = mds.coordinates.col(0);
  xy.col(1) = mds.coordinates.cols() > 1 ? Eigen::VectorXd(mds.coordinates.col(1))
                                         : Eigen::VectorXd::Zero(mds.coordinates.rows());
  // The canvas follows the data's aspect ratio (equal axes), so the scatter fills it instead of
  // leaving half of it empty; the legend (about 230 px) and axes take the rest.
  const double rx = std::max(1e-12, xy.col(0).maxCoeff() - xy.col(0).minCoeff());
  const double ry = std::max(1e-12, xy.col(1).maxCoeff() - xy.col(1).minCoeff());
  const double height = std::clamp(600.0 * ry / rx + 150.0, 420.0, 900.0);
  viz::Figure fig(figure_options(figures, {.width = 900, .height = height, .title = title}));
  viz::Panel& p = fig.panel(0);
  // Share of the variance on each axis: λ_k / Σ max(λ, 0) (classical MDS, docs/analysis.md).
  const double total = mds.eigenvalues.cwiseMax(0.0).sum();
  auto axis = [&](int k) {
    char s[64];
    const double share = total > 0 && k < mds.eigenvalues.size()
                             ? 100.0 * std::max(0.0, mds.eigenvalues(k)) / total
                             : 0.0;
    std::snprintf(s, sizeof s, "MDS %d (%.1f %% of variance)", k + 1, share);
    return std::string(s);
  };
  p.set_axes(true).set_grid(true).set_equal_aspect(true).set_x_label(axis(0)).set_y_label(axis(1));
  // Label names go just above the top vertex of their hull, drawn over the markers, moved
  // where two would overlap (neighbouring species) or leave the plot.
  std::vector<std::pair<Vec2, std::string>> hull_names;
  if (options.mds_hulls) {
    int n_labels = 0;
    for (int l : labels) n_labels = std::max(n_labels, l + 1);
    for (int l = 0; l < n_labels; ++l) {
      std::vector<Vec2> pts;
      for (size_t k = 0; k < labels.size(); ++k)
        if (labels[k] == l) pts.push_back(xy.row(static_cast<Eigen::Index>(k)).transpose());
      const Points2 hull = convex_hull(pts);
      const viz::LineStyle style{.color = viz::colors::grey, .width = 1.0, .dash = {4, 3}};
      if (hull.rows() >= 3)
        p.outline(hull, style);
      else if (hull.rows() == 2)
        p.polyline(hull, style);
      if (hull.rows() >= 2 && static_cast<size_t>(l) < label_names.size()) {
        Eigen::Index top = 0;
        hull.col(1).maxCoeff(&top);
        hull_names.push_back({hull.row(top).transpose(), label_names[static_cast<size_t>(l)]});
      }
    }
  }
  // Colour = cluster, largest first; all singletons share one grey, so that a clusterer that
  // leaves many specimens alone (GEN on a sparse graph) does not spend the palette on them. Each
  // legend row says what the cluster holds: its size and its commonest labels.
  int n_clusters = 0;
  for (int c : clusters) n_clusters = std::max(n_clusters, c + 1);
  std::vector<int> size(static_cast<size_t>(n_clusters), 0);
  for (int c : clusters) ++size[static_cast<size_t>(c)];
  std::vector<int> order;
  for (int c = 0; c < n_clusters; ++c)
    if (size[static_cast<size_t>(c)] > 1) order.push_back(c);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return size[static_cast<size_t>(a)] > size[static_cast<size_t>(b)];
  });
  std::vector<int> slot(static_cast<size_t>(n_clusters), static_cast<int>(order.size()));
  for (size_t k = 0; k < order.size(); ++k)
    slot[static_cast<size_t>(order[k])] = static_cast<int>(k);
  const int singletons = n_clusters - static_cast<int>(order.size());
  std::vector<int> color_category;
  for (int c : clusters) color_category.push_back(slot[static_cast<size_t>(c)]);
  auto composition = [&](int c) {
    std::map<int, int> by_label;
    for (size_t k = 0; k < clusters.size(); ++k)
      if (clusters[k] == c) ++by_label[labels[k]];
    std::vector<std::pair<int, int>> v(by_label.begin(), by_label.end());
    std::stable_sort(v.begin(), v.end(), [](auto& a, auto& b) { return a.second > b.second; });
    // At most two labels of at most 16 bytes each (cut at a UTF-8 character boundary): long
    // species names made the legend take two thirds of the figure's width.
    auto shortened = [](std::string name) {
      if (name.size() <= 16) return name;
      size_t cut = 15;
      while (cut > 0 && (static_cast<unsigned char>(name[cut]) & 0xC0) == 0x80) --cut;
      return name.substr(0, cut) + "…";
    };
    std::string s;
    for (size_t k = 0; k < std::min<size_t>(v.size(), 2); ++k) {
      const auto l = static_cast<size_t>(v[k].first);
      s += (k ? ", " : "") +
           shortened(l < label_names.size() ? label_names[l] : std::to_string(l)) + " " +
           std::to_string(v[k].second);
    }
    return s + (v.size() > 2 ? ", …" : "");
  };
  std::vector<std::string> cluster_names;
  std::vector<viz::RGBA> palette;
  for (size_t k = 0; k < order.size(); ++k) {
    const int c = order[k];
    cluster_names.push_back(std::to_string(c) + ": " +
                            std::to_string(size[static_cast<size_t>(c)]) + " (" + composition(c) +
                            ")");
    palette.push_back(viz::category_color(static_cast<int>(k)));
  }
  if (singletons > 0) {
    cluster_names.push_back(std::to_string(singletons) + " singleton" +
                            (singletons > 1 ? "s" : ""));
    palette.push_back(viz::colors::grey);
  }
  viz::scatter_by_category(p, xy, labels, color_category, label_names, cluster_names, "label",
                           "cluster: size (labels)", 9.0, palette);
  if (!hull_names.empty()) {
    Points2 anchors(static_cast<Eigen::Index>(hull_names.size()), 2);
    std::vector<std::string> names;
    for (size_t k = 0; k < hull_names.size(); ++k) {
      anchors.row(static_cast<Eigen::Index>(k)) = hull_names[k].first.transpose();
      names.push_back(hull_names[k].second);
    }
    p.name_labels(anchors, names, {.color = viz::colors::dark_grey});
  }
  if (options.mds_ids) p.labels(xy, ids, {.font_size = 9.0});
  save_figure(fig, stem, figures);
}

}  // namespace

void report_warning(RunFolder& folder, const std::string& text) {
  std::cerr << "fdaqc: warning: " << text << "\n";
  folder.log("warning: " + text);
  std::string all;
  const auto path = folder.file("warnings.txt");
  if (std::filesystem::exists(path)) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    all = s.str();
  }
  write_file_atomic(path, all + text + "\n");
}

void run_cluster_stage(const ClusterStageInput& input, const AnalysisOptions& options,
                       const Clusterer& clusterer, const std::string& clusterer_name, int seed,
                       RunFolder& folder, int threads, const FiguresConfig& figures) {
  const int n_all = static_cast<int>(input.ids.size());
  const bool single = input.interior.size() == 0;
  if (input.labels.size() != input.ids.size() || input.boundary.rows() != n_all ||
      input.boundary.cols() != n_all ||
      (!single && (input.interior.rows() != n_all || input.interior.cols() != n_all)))
    throw InputError(
        "clustering: " + std::to_string(n_all) + " ids, " + std::to_string(input.labels.size()) +
        " labels, " + input.boundary_name + " " + std::to_string(input.boundary.rows()) + " by " +
        std::to_string(input.boundary.cols()) +
        (single ? std::string()
                : ", " + input.interior_name + " " + std::to_string(input.interior.rows()) +
                      " by " + std::to_string(input.interior.cols())) +
        ": sizes differ");
  if (n_all < 2) throw InputError("clustering: needs at least 2 specimens");

  // Maps that are not bijective (docs/analysis.md "Non-bijective maps").
  const int flagged = static_cast<int>(input.non_bijective.size());
  std::vector<int> keep(static_cast<size_t>(n_all));
  for (int k = 0; k < n_all; ++k) keep[k] = k;
  std::vector<int> excluded;
  if (input.non_bijective_known && flagged > 0) {
    std::ostringstream first;
    for (int k = 0; k < std::min(flagged, 5); ++k)
      first << (k ? ", " : "") << input.ids[input.non_bijective[k].first] << " -> "
            << input.ids[input.non_bijective[k].second];
    if (flagged > 5) first << ", ...";
    const std::string what =
        std::to_string(flagged) + " of " + std::to_string(n_all * (n_all - 1)) +
        " maps kept flipped faces after correction (not bijective: " + first.str() + ")";
    if (options.non_bijective == "fail") throw InputError("analysis.non_bijective = fail: " + what);
    if (options.non_bijective == "exclude") {
      excluded = specimens_to_exclude(n_all, input.non_bijective);
      std::string names;
      for (int e : excluded) names += (names.empty() ? "" : ", ") + input.ids[e];
      report_warning(folder, what + "; analysis.non_bijective = exclude drops " +
                                 std::to_string(excluded.size()) + " specimens: " + names);
      keep.clear();
      for (int k = 0; k < n_all; ++k)
        if (!std::binary_search(excluded.begin(), excluded.end(), k)) keep.push_back(k);
      if (keep.size() < 2)
        throw InputError("analysis.non_bijective = exclude leaves fewer than 2 specimens");
    } else {
      report_warning(folder, what +
                                 "; their d_QC averages |mu| over a folded map. They are kept "
                                 "(analysis.non_bijective: keep); exclude drops the specimens "
                                 "involved, fail stops the run");
    }
  }
  const int n = static_cast<int>(keep.size());
  std::vector<std::string> ids, label_strings;
  for (int k : keep) {
    ids.push_back(input.ids[k]);
    label_strings.push_back(input.labels[k]);
  }

  auto write = [&](const std::string& name, const Eigen::MatrixXd& m) {
    analysis::write_matrix_csv({ids, m}, folder.file("matrices/" + name + ".csv"));
  };
  const Eigen::MatrixXd fda = analysis::symmetrise(subset(input.boundary, keep));
  write(input.boundary_name, fda);
  Eigen::MatrixXd fda_n = fda, qc_n;
  if (!single) {
    const Eigen::MatrixXd qc = analysis::symmetrise(subset(input.interior, keep));
    write(input.interior_name, qc);
    fda_n = analysis::robust_normalise(fda);
    qc_n = analysis::robust_normalise(qc);
    write(input.boundary_name + "_normalised", fda_n);
    write(input.interior_name + "_normalised", qc_n);
  }

  const std::vector<int> labels = analysis::encode_labels(label_strings);
  std::vector<std::string> label_names;
  {
    std::map<int, std::string> by_code;
    for (size_t k = 0; k < labels.size(); ++k) by_code[labels[k]] = label_strings[k];
    for (const auto& [code, name] : by_code) label_names.push_back(name);
  }
  analysis::BetaSweepOptions sweep_options;
  sweep_options.steps = options.beta_steps;
  sweep_options.nmi = analysis::parse_nmi_normalisation(options.nmi);
  const analysis::BetaSweepResult sweep =
      analysis::beta_sweep(fda_n, qc_n, clusterer, labels, sweep_options);
  analysis::write_beta_sweep_csv(sweep, folder.file("beta_sweep.csv"));
  write("d_combined_best_beta", sweep.best_dissimilarity);
  const auto& best = sweep.rows[static_cast<size_t>(sweep.best)];
  const auto& by_sil = sweep.rows[static_cast<size_t>(sweep.best_silhouette)];

  // Graph diagnostics: a nearly empty thresholded graph makes GEN return singletons.
  {
    int sparse_rows = 0;
    for (const auto& r : sweep.rows) sparse_rows += nearly_empty(r.graph, n) ? 1 : 0;
    if (nearly_empty(best.graph, n)) {
      std::ostringstream s;
      s << "the similarity graph at beta* = " << num(best.beta)
        << " is nearly empty: " << best.graph.edges << " edges, " << best.graph.isolated
        << " isolated nodes, " << best.graph.components << " components for " << n << " specimens ("
        << sparse_rows << " of " << sweep.rows.size()
        << " beta values are like this; beta_sweep.csv has the graph of each), so the clusters "
           "are mostly singletons. Try a lower threshold (--set clusterer.params.graph.lambda=0 "
           "or -0.5), clusterer.params.graph.row_stats_include_diagonal=false, or a clusterer "
           "with a fixed number of clusters (--set clusterer.type=spectral --set "
           "clusterer.params.k="
        << label_names.size() << ")";
      report_warning(folder, s.str());
    }
  }

  // Honest score of the β selection (docs/analysis.md "Honest β").
  analysis::NestedLooResult nested;
  const bool have_nested = options.nested_loo && n >= 3;
  if (have_nested)
    nested = analysis::nested_loo_beta(fda_n, qc_n, clusterer, labels, sweep, sweep_options,
                                       std::max(1, threads));

  std::ostringstream clusters;
  clusters << "index,id,label,cluster,nested_beta,nested_predicted\n";
  for (int k = 0; k < n; ++k) {
    clusters << k << "," << io::csv_field(ids[static_cast<size_t>(k)]) << ","
             << io::csv_field(label_strings[static_cast<size_t>(k)]) << ","
             << sweep.best_clustering.labels[static_cast<size_t>(k)] << ",";
    if (have_nested)
      clusters << num(nested.beta[static_cast<size_t>(k)]) << ","
               << io::csv_field(label_names[static_cast<size_t>(nested.predicted[k])]);
    else
      clusters << ",";
    clusters << "\n";
  }
  write_file_atomic(folder.file("clusters.csv"), clusters.str());

  analysis::PermanovaOptions perm_options;
  perm_options.permutations = options.permutations;
  perm_options.seed = static_cast<std::uint64_t>(seed);
  std::ostringstream perm;
  perm << "matrix,beta,groups,permutations,seed,pseudo_f,r_squared,p_value\n";
  auto add_perm = [&](const std::string& name, double beta, const Eigen::MatrixXd& d) {
    const auto r = analysis::permanova(d, labels, perm_options);
    perm << name << "," << num(beta) << "," << r.n_groups << "," << r.permutations << ","
         << perm_options.seed << "," << num(r.pseudo_f) << "," << num(r.r_squared) << ","
         << num(r.p_value) << "\n";
  };
  // PERMANOVA needs at least 2 groups and more specimens than groups; without them the rest of
  // the analysis still stands.
  if (label_names.size() > 1 && n <= static_cast<int>(label_names.size()))
    folder.log("permanova: skipped, every specimen has its own label (" + std::to_string(n) +
               " groups of 1)");
  if (label_names.size() > 1 && n > static_cast<int>(label_names.size())) {
    add_perm("d_combined_best_beta", sweep.best_beta, sweep.best_dissimilarity);
    if (!single) {
      add_perm(input.boundary_name + "_normalised", 1.0, fda_n);
      add_perm(input.interior_name + "_normalised", 0.0, qc_n);
    }
    write_file_atomic(folder.file("permanova.csv"), perm.str());
  }

  std::ostringstream scores;
  scores << "beta_star,n_clusters,n_singletons,ari,nmi,purity,loo_1nn,clusterer,nmi_normalisation,"
            "graph_edges,graph_isolated,graph_components,silhouette_beta,silhouette,"
            "silhouette_n_clusters,silhouette_ari,silhouette_nmi,silhouette_purity,"
            "vote_accuracy,vote_ari,nested_loo_accuracy,nested_loo_ari,nested_beta_min,nested_beta_"
            "median,"
            "nested_beta_max,non_bijective_maps,non_bijective_policy,excluded_specimens\n";
  scores << num(best.beta) << "," << best.n_clusters << "," << best.n_singletons << ","
         << num(best.ari) << "," << num(best.nmi) << "," << num(best.purity) << ","
         << num(best.loo_1nn) << "," << io::csv_field(clusterer_name) << "," << options.nmi << ",";
  if (best.graph.available)
    scores << best.graph.edges << "," << best.graph.isolated << "," << best.graph.components;
  else
    scores << ",,";
  scores << "," << num(by_sil.beta) << "," << num(by_sil.silhouette) << "," << by_sil.n_clusters
         << "," << num(by_sil.ari) << "," << num(by_sil.nmi) << "," << num(by_sil.purity) << ",";
  if (have_nested) {
    std::vector<double> b = nested.beta;
    std::sort(b.begin(), b.end());
    const double median =
        b.size() % 2 ? b[b.size() / 2] : 0.5 * (b[b.size() / 2 - 1] + b[b.size() / 2]);
    scores << num(nested.in_sample_accuracy) << "," << num(nested.in_sample_ari) << ","
           << num(nested.accuracy) << "," << num(nested.ari) << "," << num(b.front()) << ","
           << num(median) << "," << num(b.back());
  } else {
    scores << ",,,,,,";
  }
  scores << "," << (input.non_bijective_known ? std::to_string(flagged) : "unknown") << ","
         << options.non_bijective << ",";
  {
    std::string names;
    for (int e : excluded) names += (names.empty() ? "" : ";") + input.ids[e];
    scores << io::csv_field(names) << "\n";
  }
  write_file_atomic(folder.file("scores.csv"), scores.str());

  const analysis::MdsResult mds = analysis::classical_mds(sweep.best_dissimilarity, std::min(2, n));
  std::ostringstream mds_csv;
  mds_csv << "index,id,label,cluster,mds1,mds2\n";
  for (int k = 0; k < n; ++k)
    mds_csv << k << "," << io::csv_field(ids[static_cast<size_t>(k)]) << ","
            << io::csv_field(label_strings[static_cast<size_t>(k)]) << ","
            << sweep.best_clustering.labels[static_cast<size_t>(k)] << ","
            << num(mds.coordinates(k, 0)) << ","
            << num(mds.coordinates.cols() > 1 ? mds.coordinates(k, 1) : 0.0) << "\n";
  write_file_atomic(folder.file("mds.csv"), mds_csv.str());

  if (options.figures) {
    char title[256];
    std::snprintf(title, sizeof title, "β sweep (%s): β* = %.2f, ARI %.3f, NMI %.3f",
                  clusterer_name.c_str(), best.beta, best.ari, best.nmi);
    write_beta_figure(sweep, title, folder.file("figures/beta_sweep"), figures);
    std::snprintf(title, sizeof title, "classical MDS of D(β* = %.2f): %d clusters", best.beta,
                  best.n_clusters);
    write_mds_figure(mds, ids, labels, label_names, sweep.best_clustering.labels, options, title,
                     folder.file("figures/mds"), figures);
  }
  std::string line = "analysis: beta* = " + num(best.beta) + ", ARI " + num(best.ari) + ", NMI (" +
                     options.nmi + ") " + num(best.nmi) + ", purity " + num(best.purity) + ", " +
                     std::to_string(best.n_clusters) + " clusters";
  if (best.graph.available)
    line += "; graph at beta*: " + std::to_string(best.graph.edges) + " edges, " +
            std::to_string(best.graph.isolated) + " isolated, " +
            std::to_string(best.graph.components) + " components, " +
            std::to_string(best.graph.threshold_passes) + " thresholding passes";
  line += "; label-free beta (silhouette) " + num(by_sil.beta) + ": ARI " + num(by_sil.ari);
  if (have_nested)
    line += "; nested leave-one-out accuracy " + num(nested.accuracy) + ", ARI " + num(nested.ari) +
            " (the in-sample beta* overstates the scores by reusing labels)";
  folder.log(line);
}

}  // namespace fdaqc
