// The `template` task (template/template_run.h, docs/template.md).
#include "fdaqc/template/template_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fdaqc/analysis/matrices.h"
#include "fdaqc/analysis/permanova.h"
#include "fdaqc/analysis/scores.h"
#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/options.h"
#include "fdaqc/io/dataset.h"
#include "fdaqc/mesh/geometry.h"
#include "fdaqc/mesh/openmesh_adapter.h"
#include "fdaqc/morph/morph.h"
#include "fdaqc/pipeline/fingerprint.h"
#include "fdaqc/pipeline/interrupt.h"
#include "fdaqc/pipeline/morph_pair.h"
#include "fdaqc/pipeline/morph_run.h"
#include "fdaqc/pipeline/progress.h"
#include "fdaqc/template/morphospace.h"
#include "fdaqc/template/template_maps.h"
#include "fdaqc/viz/figure.h"

namespace fdaqc {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string num(double x) { return config::shortest_double(x); }

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

// A CSV field: quoted when it holds a separator, a quote or a line break (RFC 4180).
std::string field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string points_csv(const Points2& p) {
  std::ostringstream o;
  o << "x,y\n";
  for (Eigen::Index i = 0; i < p.rows(); ++i) o << num(p(i, 0)) << "," << num(p(i, 1)) << "\n";
  return o.str();
}

// Reads the x,y file written by points_csv() (resume). Throws IOError naming file and line.
Points2 read_points_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw IOError(path.string() + ": cannot be read");
  std::string line;
  std::getline(in, line);
  if (trim(line) != "x,y") throw IOError(path.string() + ":1: expected the header x,y");
  std::vector<Vec2> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const size_t comma = line.find(',');
    try {
      if (comma == std::string::npos) throw std::invalid_argument("no comma");
      size_t used = 0;
      const double x = std::stod(line.substr(0, comma), &used);
      const double y = std::stod(line.substr(comma + 1));
      if (!std::isfinite(x) || !std::isfinite(y)) throw std::invalid_argument("not finite");
      rows.emplace_back(x, y);
    } catch (const std::exception&) {
      throw IOError(path.string() + ":" + std::to_string(line_no) + ": expected two numbers x,y");
    }
  }
  Points2 p(static_cast<Eigen::Index>(rows.size()), 2);
  for (size_t i = 0; i < rows.size(); ++i)
    p.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  return p;
}

viz::FigureOptions figure_options(const FiguresConfig& figures, viz::FigureOptions defaults) {
  const viz::PageSetup page{.width = figures.width,
                            .height = figures.height,
                            .unit = figures.unit,
                            .dpi = figures.dpi,
                            .font_size = figures.font_size};
  return page.apply(std::move(defaults));
}

Eigen::Matrix2d rotation(double a) {
  Eigen::Matrix2d r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r;
}

// A specimen's registered outline drawn over the mean: the matched points g(t_i), with the
// registration's rotation and the collection's mean size and position (what the Karcher mean
// averages, in the mean's frame).
Points2 aligned_outline(const KarcherMean& mean, const ShootingVector& s, const SrvfCurve& shape) {
  Points2 p = boundary_targets(s.registration, shape);
  ClosedCurve c{p};
  const double length = perimeter(c);
  const Vec2 centroid = p.colwise().mean().transpose();
  p = ((p.rowwise() - centroid.transpose()) / length) *
      rotation(s.registration.rotation).transpose();
  p *= mean.mean_length;
  p.rowwise() += mean.mean_centroid.transpose();
  return p;
}

// Convex hull (Andrew's monotone chain), CCW; fewer than 3 distinct points are returned as is.
Points2 convex_hull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) {
    Points2 out(static_cast<Eigen::Index>(pts.size()), 2);
    for (size_t i = 0; i < pts.size(); ++i)
      out.row(static_cast<Eigen::Index>(i)) = pts[i].transpose();
    return out;
  }
  auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Vec2> h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i - 1]) <= 0) --k;
    h[k++] = pts[i - 1];
  }
  h.resize(k - 1);
  Points2 out(static_cast<Eigen::Index>(h.size()), 2);
  for (size_t i = 0; i < h.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = h[i].transpose();
  return out;
}

Eigen::VectorXd ranks(const std::vector<double>& v) {
  std::vector<size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  Eigen::VectorXd r(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double mean_rank = 0.5 * static_cast<double>(i + j) + 1.0;
    for (size_t k = i; k <= j; ++k) r(static_cast<Eigen::Index>(order[k])) = mean_rank;
    i = j + 1;
  }
  return r;
}

struct Group {
  std::string label;
  std::vector<int> members;
};

std::vector<Group> groups_by_label(const std::vector<Specimen>& specimens) {
  std::vector<Group> groups;
  for (int i = 0; i < static_cast<int>(specimens.size()); ++i) {
    auto it = std::find_if(groups.begin(), groups.end(),
                           [&](const Group& g) { return g.label == specimens[i].label; });
    if (it == groups.end()) {
      groups.push_back({specimens[i].label, {}});
      it = groups.end() - 1;
    }
    it->members.push_back(i);
  }
  return groups;
}

// A template map as one line of the maps journal (everything the outputs read from it; doubles
// in nlohmann's round-trip form, so a resumed run writes the same files).
nlohmann::json map_record(int i, const std::string& id, const TemplateMap& m) {
  std::vector<double> mu;
  mu.reserve(static_cast<size_t>(2 * m.map.mu.size()));
  for (Eigen::Index f = 0; f < m.map.mu.size(); ++f) {
    mu.push_back(m.map.mu(f).real());
    mu.push_back(m.map.mu(f).imag());
  }
  return {{"i", i},
          {"id", id},
          {"d_qc", m.d_qc},
          {"max_abs_mu", m.map.max_abs_mu},
          {"mean_abs_mu", m.map.mean_abs_mu},
          {"flipped_faces", m.map.flipped_faces},
          {"boundary_in_order", m.map.boundary_in_order},
          {"branch", m.map.branch},
          {"status", static_cast<int>(m.map.status)},
          {"message", m.map.message},
          {"corrector_iterations", m.map.iterations},
          {"map_ms", m.map_ms},
          {"mu", mu}};
}

// The inverse of map_record(); `faces` is the template mesh's face count. Throws IOError naming
// the journal line for a record that does not fit.
void read_map_record(const nlohmann::json& j, Eigen::Index faces, TemplateMap& m,
                     const std::string& where) {
  try {
    const std::vector<double> mu = j.at("mu").get<std::vector<double>>();
    if (static_cast<Eigen::Index>(mu.size()) != 2 * faces)
      throw std::runtime_error("mu has " + std::to_string(mu.size() / 2) +
                               " faces, the template mesh " + std::to_string(faces));
    m.map.mu.resize(faces);
    for (Eigen::Index f = 0; f < faces; ++f)
      m.map.mu(f) = {mu[static_cast<size_t>(2 * f)], mu[static_cast<size_t>(2 * f + 1)]};
    m.d_qc = j.at("d_qc").get<double>();
    m.map.max_abs_mu = j.at("max_abs_mu").get<double>();
    m.map.mean_abs_mu = j.at("mean_abs_mu").get<double>();
    m.map.flipped_faces = j.at("flipped_faces").get<int>();
    m.map.boundary_in_order = j.at("boundary_in_order").get<bool>();
    m.map.branch = j.at("branch").get<std::string>();
    m.map.status = static_cast<Status>(j.at("status").get<int>());
    m.map.message = j.at("message").get<std::string>();
    m.map.iterations = j.at("corrector_iterations").get<int>();
    m.map_ms = j.at("map_ms").get<double>();
  } catch (const std::exception& e) {
    throw IOError(where + ": not a template map record (" + e.what() + ")");
  }
}

// Reads a file of landmark,x,y rows (mean landmark checkpoints); header only = none.
Points2 read_landmarks_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw IOError(path.string() + ": cannot be read");
  std::string line;
  std::getline(in, line);
  if (trim(line) != "landmark,x,y")
    throw IOError(path.string() + ":1: expected the header landmark,x,y");
  std::vector<Vec2> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const size_t a = line.find(','), b = line.find(',', a + 1);
    try {
      if (a == std::string::npos || b == std::string::npos) throw std::invalid_argument("fields");
      const double x = std::stod(line.substr(a + 1, b - a - 1));
      const double y = std::stod(line.substr(b + 1));
      if (!std::isfinite(x) || !std::isfinite(y)) throw std::invalid_argument("not finite");
      rows.emplace_back(x, y);
    } catch (const std::exception&) {
      throw IOError(path.string() + ":" + std::to_string(line_no) + ": expected landmark,x,y");
    }
  }
  Points2 p(static_cast<Eigen::Index>(rows.size()), 2);
  for (size_t i = 0; i < rows.size(); ++i)
    p.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  return p;
}

std::string landmarks_csv(const Points2& p) {
  std::ostringstream lm;
  lm << "landmark,x,y\n";
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    lm << i + 1 << "," << num(p(i, 0)) << "," << num(p(i, 1)) << "\n";
  return lm.str();
}

const char* const kMapsJournal = "template_maps.journal.jsonl";

}  // namespace

double spearman_upper(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != a.cols() || b.rows() != b.cols() || a.rows() != b.rows())
    throw InputError("rank correlation: matrices of different sizes");
  if (a.rows() < 3) throw InputError("rank correlation: needs at least 3 specimens");
  std::vector<double> x, y;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = i + 1; j < a.cols(); ++j) {
      x.push_back(a(i, j));
      y.push_back(b(i, j));
    }
  Eigen::VectorXd rx = ranks(x), ry = ranks(y);
  rx.array() -= rx.mean();
  ry.array() -= ry.mean();
  const double denom = rx.norm() * ry.norm();
  return denom > 0 ? rx.dot(ry) / denom : 0.0;
}

RunFingerprint template_fingerprint(const ResolvedPipeline& pipeline,
                                    const std::vector<Specimen>& specimens) {
  RunFingerprint f = make_run_fingerprint(pipeline.resolved, specimens);
  // The template options that act after the maps (the morphospace, statistics, figures) do not
  // change the mean or a map; the Karcher options do.
  if (f.config.contains("template") && f.config["template"].is_object())
    for (const char* key : {"beta", "components", "permutations", "groups", "compare", "figures"})
      f.config["template"].erase(key);
  return f;
}

void check_template_resumable(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                              const std::filesystem::path& dir) {
  const std::string manifest = resolve_path(loaded, loaded.config.dataset.manifest);
  if (manifest.empty()) throw ConfigError(loaded.file + ": dataset.manifest is not set");
  const std::vector<Specimen> specimens = io::load_dataset(manifest, loaded.config.dataset.loading);
  const JournalCheck check =
      check_journal(dir / kMapsJournal, template_fingerprint(pipeline, specimens));
  if (!check.exists && std::filesystem::exists(dir / "karcher_state.csv"))
    throw InputError((dir / kMapsJournal).string() +
                     ": missing, so the Karcher state of this folder cannot be checked against "
                     "the config; start a new run in another folder");
}

TemplateSummary run_template(const LoadedConfig& loaded, const ResolvedPipeline& pipeline,
                             int threads, bool resume, RunFolder& folder) {
  const auto start_all = Clock::now();
  const RunConfig& c = loaded.config;
  const TemplateTaskOptions& o = c.template_;
  const std::string manifest = resolve_path(loaded, c.dataset.manifest);
  if (manifest.empty()) throw ConfigError(loaded.file + ": dataset.manifest is not set");
  // A comparison matrix that cannot be opened fails before the outlines are loaded (traced
  // images take seconds); its content is checked against the specimens below.
  if (!o.compare.empty()) {
    const std::string path = resolve_path(loaded, o.compare);
    if (!std::ifstream(path))
      throw IOError(loaded.file + ": template.compare: cannot open matrix file '" + path + "'");
  }
  io::DatasetReport report;
  const std::vector<Specimen> specimens = io::load_dataset(manifest, c.dataset.loading, &report);
  for (const auto& line : report.lines()) folder.log(line);
  const int n = static_cast<int>(specimens.size());
  if (n < 3)
    throw InputError(manifest + ": a template analysis needs at least 3 specimens, got " +
                     std::to_string(n));
  const std::vector<Group> groups = groups_by_label(specimens);
  std::vector<std::string> labels;
  for (const Specimen& s : specimens) labels.push_back(s.label);
  const std::vector<int> label_codes = analysis::encode_labels(labels);

  // The two groups whose means are morphed: named, or the two largest (first in manifest order
  // among equals).
  std::vector<int> morph_groups;
  if (!o.groups.empty()) {
    if (o.groups.size() != 2)
      throw ConfigError(loaded.file + ": template.groups: needs exactly two labels, got " +
                        std::to_string(o.groups.size()));
    for (const std::string& g : o.groups) {
      auto it =
          std::find_if(groups.begin(), groups.end(), [&](const Group& x) { return x.label == g; });
      if (it == groups.end())
        throw ConfigError(loaded.file + ": template.groups: no specimen has the label '" + g + "'");
      morph_groups.push_back(static_cast<int>(it - groups.begin()));
    }
  } else if (groups.size() >= 2) {
    std::vector<int> order(groups.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return groups[a].members.size() > groups[b].members.size();
    });
    morph_groups = {order[0], order[1]};
  }

  // The all-pairs matrix to compare with, read before the work so a bad file fails early.
  analysis::LabelledMatrix compare;
  std::vector<int> compare_index;
  if (!o.compare.empty()) {
    compare = analysis::read_matrix_csv(resolve_path(loaded, o.compare));
    for (const Specimen& s : specimens) {
      auto it = std::find(compare.ids.begin(), compare.ids.end(), s.id);
      if (it == compare.ids.end())
        throw InputError(o.compare + ": specimen '" + s.id + "' is not in the comparison matrix");
      compare_index.push_back(static_cast<int>(it - compare.ids.begin()));
    }
  }

  std::vector<PreparedShape> shapes;
  shapes.reserve(specimens.size());
  for (const Specimen& s : specimens)
    shapes.push_back(prepare_target(s, c.dataset.n_samples, c.dataset.use_landmarks));

  // The maps journal: its header is the fingerprint of everything that determines the mean and
  // the maps (template_fingerprint()); a resume with another config or dataset is refused
  // (check_template_resumable(), before the folder is touched), and the maps it holds are reused.
  const std::filesystem::path journal = folder.path() / kMapsJournal;
  const RunFingerprint fingerprint = template_fingerprint(pipeline, specimens);
  std::map<int, nlohmann::json> journalled;
  {
    std::string text = journal_header_line(fingerprint) + "\n";
    if (resume) {
      const JournalCheck check = check_journal(journal, fingerprint);
      if (check.torn_line > 0)
        folder.log(journal.string() + ":" + std::to_string(check.torn_line) +
                   ": warning: dropped an incomplete last line (left by a killed run)");
      if (check.exists) {
        std::ifstream in(journal);
        std::string line;
        std::getline(in, line);  // the header, checked
        for (int line_no = 2; std::getline(in, line); ++line_no) {
          if (trim(line).empty() || !nlohmann::json::accept(line)) continue;
          nlohmann::json j = nlohmann::json::parse(line);
          const std::string where = journal.string() + ":" + std::to_string(line_no);
          const int i = j.value("i", -1);
          if (i < 0 || i >= n || j.value("id", std::string()) != specimens[i].id)
            throw IOError(where + ": the record does not belong to this dataset");
          text += line + "\n";
          journalled[i] = std::move(j);
        }
      }
    }
    write_file_atomic(journal, text);  // resume: without a torn tail line; new run: the header
  }

  // Karcher mean, checkpointed after every round for --resume: karcher_state.csv (the polygon
  // the mean was prepared from), karcher_state.json (updates, step), karcher_landmarks.csv
  // (the mean landmarks of the round before, what the next landmark change is measured from)
  // and karcher.csv so far.
  KarcherOptions k;
  k.max_iterations = o.max_iterations;
  k.tolerance = o.tolerance;
  k.step = o.step;
  k.threads = threads;
  k.noise_factor = o.noise_factor;
  TemplateLandmarkOptions lk;
  lk.tolerance = o.landmark_tolerance;
  std::string karcher_log =
      "round,iterations,gradient_norm,vertical_norm,cost,step,landmark_change,noise_floor\n";
  int rounds = 0;
  const std::filesystem::path state = folder.path() / "karcher_state.csv";
  const std::filesystem::path state_json = folder.path() / "karcher_state.json";
  const std::filesystem::path state_landmarks = folder.path() / "karcher_landmarks.csv";
  if (resume && std::filesystem::exists(state_json)) {
    std::ifstream in(state_json);
    try {
      const nlohmann::json j = nlohmann::json::parse(in);
      k.iterations_done = j.at("iterations").get<int>();
      k.step = j.at("step").get<double>();
      rounds = j.at("round").get<int>();
      if (!j.at("previous_gradient_norm").is_null())
        k.previous_gradient = j.at("previous_gradient_norm").get<double>();
    } catch (const std::exception& e) {
      throw IOError(state_json.string() + ": not a Karcher state (" + e.what() + ")");
    }
    if (k.iterations_done > 0) {
      k.start = read_points_csv(state);
      if (k.start.rows() != c.dataset.n_samples)
        throw InputError(state.string() + ": " + std::to_string(k.start.rows()) +
                         " points, the config has dataset.n_samples " +
                         std::to_string(c.dataset.n_samples));
    }
    if (std::filesystem::exists(state_landmarks)) lk.previous = read_landmarks_csv(state_landmarks);
    // The rounds before the one resumed from (it is registered again, with the same result).
    std::ifstream log(folder.file("karcher.csv"));
    std::string line;
    std::getline(log, line);
    for (int r = 0; r < rounds && std::getline(log, line); ++r) karcher_log += line + "\n";
    folder.log("resume: the Karcher mean continues from karcher_state.csv after " +
               std::to_string(k.iterations_done) + " updates");
  }
  lk.on_update = [&](const Points2& before, const Points2&) {
    write_file_atomic(state_landmarks, landmarks_csv(before));
  };
  k.on_round = [&](const KarcherRound& r, const KarcherIterate& it) {
    std::ostringstream row;
    row << rounds << "," << r.iterations << "," << num(r.gradient_norm) << ","
        << num(r.vertical_norm) << "," << num(r.cost) << "," << num(r.step) << ","
        << (std::isnan(r.companion_change) ? std::string() : num(r.companion_change)) << ","
        << (std::isnan(r.noise_floor) ? std::string() : num(r.noise_floor)) << "\n";
    karcher_log += row.str();
    // The polygon the mean was prepared from: a resume prepares the same mean from it.
    if (it.source.rows() > 0) write_file_atomic(state, points_csv(it.source));
    write_file_atomic(folder.file("karcher.csv"), karcher_log);
    write_file_atomic(state_json, nlohmann::json{{"round", rounds},
                                                 {"iterations", r.iterations},
                                                 {"step", r.step > 0 ? r.step : k.step},
                                                 {"gradient_norm", r.gradient_norm},
                                                 {"previous_gradient_norm",
                                                  std::isnan(r.previous_gradient_norm)
                                                      ? nlohmann::json()
                                                      : nlohmann::json(r.previous_gradient_norm)}}
                                          .dump() +
                                      "\n");
    ++rounds;
    folder.log("Karcher mean: " + std::to_string(r.iterations) + " updates, gradient norm " +
               num(r.gradient_norm) + ", cost " + num(r.cost));
    std::cerr << "fdaqc: Karcher mean: " << r.iterations << " updates, |grad| "
              << num(r.gradient_norm) << ", cost " << num(r.cost) << "\n";
    if (stop_requested())
      throw Interrupted("stopped during the Karcher mean after " + std::to_string(r.iterations) +
                        " updates; --resume continues from karcher_state.csv");
  };
  install_stop_handlers();
  const auto start_karcher = Clock::now();
  const CollectionTemplate tmpl = build_template(shapes, *pipeline.registrar, *pipeline.mesher,
                                                 *pipeline.beltrami_solver, k, lk);
  TemplateSummary summary;
  summary.karcher_seconds = seconds_since(start_karcher);
  summary.specimens = n;
  summary.iterations = tmpl.mean.iterations;
  summary.converged = tmpl.mean.converged;
  summary.karcher_status = tmpl.mean.converged        ? "converged"
                           : tmpl.mean.at_noise_floor ? "noise_floor"
                           : tmpl.mean.stalled        ? "stalled"
                                                      : "max_iterations";
  summary.noise_floor = tmpl.mean.noise_floor;
  summary.gradient_norm = tmpl.mean.gradient_norm;
  std::cerr << "fdaqc: Karcher mean: noise floor of the gradient " << num(tmpl.mean.noise_floor)
            << "\n";
  write_file_atomic(folder.file("karcher.csv"), karcher_log);
  write_file_atomic(folder.file("mean_outline.csv"), points_csv(tmpl.specimen->outline.points));
  const Points2& mean_lm = tmpl.shape.landmarks;
  if (mean_lm.rows() > 0)
    write_file_atomic(folder.file("mean_landmarks.csv"), landmarks_csv(mean_lm));
  if (!tmpl.mean.converged && !tmpl.mean.at_noise_floor)
    folder.log("warning: the Karcher mean stopped at " + std::to_string(tmpl.mean.iterations) +
               " updates with gradient norm " + num(tmpl.mean.gradient_norm) + " (tolerance " +
               num(o.tolerance) + ")");

  // One map per specimen from the template, journalled as it finishes (reused on --resume).
  const auto start_maps = Clock::now();
  ProgressReporter progress("template maps", n);
  progress.begin();
  const Eigen::Index template_faces = tmpl.shape.mesh.mesh.n_faces();
  std::mutex journal_mutex;
  std::ofstream journal_out(journal, std::ios::app);
  if (!journal_out) throw IOError(journal.string() + ": cannot be opened for appending");
  if (!journalled.empty())
    folder.log("resume: " + std::to_string(journalled.size()) + " of " + std::to_string(n) +
               " template maps taken from " + std::string(kMapsJournal));
  const std::vector<TemplateMap> maps = map_from_template(
      tmpl, shapes, *pipeline.overlap_corrector, *pipeline.beltrami_solver, threads, &progress,
      [&](int i, TemplateMap& m) {
        const auto it = journalled.find(i);
        if (it == journalled.end()) return false;
        read_map_record(it->second, template_faces, m,
                        journal.string() + ": specimen '" + specimens[i].id + "'");
        return true;
      },
      [&](int i, const TemplateMap& m) {
        {
          std::lock_guard<std::mutex> lock(journal_mutex);
          journal_out << map_record(i, specimens[i].id, m).dump() << "\n";
          journal_out.flush();
          if (!journal_out) throw IOError(journal.string() + ": write failed");
        }
        if (stop_requested())
          throw Interrupted("stopped during the template maps; --resume continues from " +
                            std::string(kMapsJournal));
      });
  progress.finish();
  summary.maps_seconds = seconds_since(start_maps);
  const TriMesh& mesh = tmpl.shape.mesh.mesh;
  const Eigen::Index nf = mesh.n_faces();
  {
    std::ostringstream sp, mu;
    sp << "id,label,d_fda,d_qc,max_abs_mu,flipped_faces,bijective,branch,status,map_ms\n";
    mu << "id,face,mu_re,mu_im\n";
    for (int i = 0; i < n; ++i) {
      const TemplateMap& m = maps[static_cast<size_t>(i)];
      summary.mean_d_fda += m.d_fda / n;
      summary.mean_d_qc += m.d_qc / n;
      if (!m.map.bijective()) ++summary.non_bijective_maps;
      sp << field(specimens[i].id) << "," << field(specimens[i].label) << "," << num(m.d_fda) << ","
         << num(m.d_qc) << "," << num(m.map.max_abs_mu) << "," << m.map.flipped_faces << ","
         << (m.map.bijective() ? "true" : "false") << "," << m.map.branch << ","
         << to_string(m.map.status) << "," << num(m.map_ms) << "\n";
      for (Eigen::Index f = 0; f < nf; ++f)
        mu << field(specimens[i].id) << "," << f << "," << num(m.map.mu(f).real()) << ","
           << num(m.map.mu(f).imag()) << "\n";
    }
    write_file_atomic(folder.file("specimens.csv"), sp.str());
    write_file_atomic(folder.file("mu.csv"), mu.str());
  }
  Eigen::VectorXd mean_abs_mu = Eigen::VectorXd::Zero(nf);
  for (const TemplateMap& m : maps) mean_abs_mu += m.map.mu.cwiseAbs() / n;
  write_mesh_file(folder.file("template_mesh.ply"), mesh, nullptr, {{"mean_abs_mu", mean_abs_mu}});

  // Morphospace.
  MorphospaceOptions mo;
  mo.beta = o.beta;
  mo.max_components = o.components;
  const Morphospace space = build_morphospace(tmpl, maps, mo);
  summary.joint_pc1_ratio = space.joint.ratio.size() > 0 ? space.joint.ratio(0) : 0.0;
  auto scores_csv = [&](const Pca& p) {
    std::ostringstream s;
    s << "id,label";
    for (Eigen::Index a = 0; a < p.scores.cols(); ++a) s << ",PC" << a + 1;
    s << "\n";
    for (int i = 0; i < n; ++i) {
      s << field(specimens[i].id) << "," << field(specimens[i].label);
      for (Eigen::Index a = 0; a < p.scores.cols(); ++a) s << "," << num(p.scores(i, a));
      s << "\n";
    }
    return s.str();
  };
  write_file_atomic(folder.file("scores.csv"), scores_csv(space.joint));
  write_file_atomic(folder.file("scores_boundary.csv"), scores_csv(space.boundary));
  write_file_atomic(folder.file("scores_interior.csv"), scores_csv(space.interior));
  {
    std::ostringstream v;
    v << "pca,component,variance,ratio,cumulative\n";
    const std::pair<const char*, const Pca*> all[] = {
        {"joint", &space.joint}, {"boundary", &space.boundary}, {"interior", &space.interior}};
    for (const auto& [name, p] : all) {
      double cumulative = 0.0;
      for (Eigen::Index a = 0; a < p->variance.size(); ++a) {
        cumulative += p->ratio(a);
        v << name << "," << a + 1 << "," << num(p->variance(a)) << "," << num(p->ratio(a)) << ","
          << num(cumulative) << "\n";
      }
    }
    write_file_atomic(folder.file("variance.csv"), v.str());
  }
  {
    // Loadings by coordinate: boundary sample i (x, y) and template face f (Re μ, Im μ).
    const int nn = space.n_samples;
    auto coordinate_names = [&](bool boundary, bool interior) {
      std::vector<std::string> names;
      if (boundary) {
        for (int i = 0; i < nn; ++i) names.push_back("x" + std::to_string(i));
        for (int i = 0; i < nn; ++i) names.push_back("y" + std::to_string(i));
      }
      if (interior) {
        for (Eigen::Index f = 0; f < nf; ++f) names.push_back("re" + std::to_string(f));
        for (Eigen::Index f = 0; f < nf; ++f) names.push_back("im" + std::to_string(f));
      }
      return names;
    };
    auto loadings_csv = [&](const Pca& p, const std::vector<std::string>& names) {
      std::ostringstream s;
      s << "coordinate";
      for (Eigen::Index a = 0; a < p.loadings.cols(); ++a) s << ",PC" << a + 1;
      s << "\n";
      for (Eigen::Index r = 0; r < p.loadings.rows(); ++r) {
        s << names[static_cast<size_t>(r)];
        for (Eigen::Index a = 0; a < p.loadings.cols(); ++a) s << "," << num(p.loadings(r, a));
        s << "\n";
      }
      return s.str();
    };
    write_file_atomic(folder.file("loadings_boundary.csv"),
                      loadings_csv(space.boundary, coordinate_names(true, false)));
    write_file_atomic(folder.file("loadings_interior.csv"),
                      loadings_csv(space.interior, coordinate_names(false, true)));
    write_file_atomic(folder.file("loadings_joint.csv"),
                      loadings_csv(space.joint, coordinate_names(true, true)));
  }

  // Statistics on the template dissimilarity.
  std::vector<std::string> ids;
  for (const Specimen& s : specimens) ids.push_back(s.id);
  const Eigen::MatrixXd d = space.joint_distances();
  analysis::write_matrix_csv({ids, d}, folder.file("d_template.csv"));
  nlohmann::json stats;
  {
    std::ostringstream st;
    st << "statistic,value\n";
    auto put = [&](const std::string& name, double value) {
      st << name << "," << num(value) << "\n";
      stats[name] = value;
    };
    if (groups.size() >= 2 && static_cast<int>(groups.size()) < n) {
      analysis::PermanovaOptions po;
      po.permutations = o.permutations;
      po.seed = static_cast<std::uint64_t>(c.seed);
      try {
        const analysis::PermanovaResult pr = analysis::permanova(d, label_codes, po);
        put("permanova_pseudo_f", pr.pseudo_f);
        put("permanova_r_squared", pr.r_squared);
        put("permanova_p_value", pr.p_value);
      } catch (const InputError& e) {
        folder.log(std::string("warning: PERMANOVA: ") + e.what());
      }
      put("loo_1nn", analysis::loo_1nn_accuracy(d, label_codes));
    }
    if (pipeline.clusterer) {
      const Clustering cl = pipeline.clusterer->cluster(d);
      put("clusters", cl.n_clusters);
      if (groups.size() >= 2) {
        put("ari", analysis::adjusted_rand_index(label_codes, cl.labels));
        put("nmi", analysis::normalized_mutual_information(label_codes, cl.labels));
      }
    }
    if (!compare_index.empty()) {
      Eigen::MatrixXd all(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) all(i, j) = compare.values(compare_index[i], compare_index[j]);
      put("spearman_vs_compare", spearman_upper(d, all));
      // The boundary and interior parts alone, for the two all-pairs terms.
      Eigen::MatrixXd db(n, n), dm(n, n);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          db(i, j) = (space.boundary_coords.row(i) - space.boundary_coords.row(j)).norm();
          dm(i, j) = (space.interior_coords.row(i) - space.interior_coords.row(j)).norm();
        }
      put("spearman_boundary_vs_compare", spearman_upper(db, all));
      put("spearman_interior_vs_compare", spearman_upper(dm, all));
    }
    write_file_atomic(folder.file("statistics.csv"), st.str());
  }

  // Group means and the FDA-QC morph between two of them.
  LbsSystems systems = make_lbs_systems(tmpl.shape, *pipeline.beltrami_solver);
  std::vector<ReconstructedShape> group_shapes;
  {
    std::ostringstream gm;
    gm << "group,i,x,y\n";
    for (const Group& g : groups) {
      group_shapes.push_back(reconstruct_shape(tmpl, group_mean(space, g.members), systems));
      const Points2& b = group_shapes.back().boundary;
      for (Eigen::Index i = 0; i < b.rows(); ++i)
        gm << field(g.label) << "," << i << "," << num(b(i, 0)) << "," << num(b(i, 1)) << "\n";
    }
    write_file_atomic(folder.file("group_means.csv"), gm.str());
  }
  nlohmann::json group_morph;
  if (morph_groups.size() == 2) {
    std::vector<Specimen> ends(2);
    std::vector<PreparedShape> prepared;
    for (int e = 0; e < 2; ++e) {
      const ReconstructedShape& r = group_shapes[static_cast<size_t>(morph_groups[e])];
      ends[e].id = "mean_" + groups[morph_groups[e]].label;
      ends[e].label = groups[morph_groups[e]].label;
      ends[e].outline.points = r.boundary;
      if (r.landmarks.rows() > 0) {
        ends[e].landmarks.points = r.landmarks;
        ends[e].landmarks.missing.assign(static_cast<size_t>(r.landmarks.rows()), false);
      }
    }
    for (int e = 0; e < 2; ++e)
      prepared.push_back(
          prepare_shape(ends[e], c.dataset.n_samples, *pipeline.mesher, c.dataset.use_landmarks));
    LbsSystems morph_systems = make_lbs_systems(prepared[0], *pipeline.beltrami_solver);
    MorphOptions mopt;
    mopt.steps = c.morph.steps;
    mopt.untangle_rounds = c.morph.untangle_rounds;
    const PairMorph pm = morph_pair(prepared[0], prepared[1], *pipeline.registrar,
                                    *pipeline.overlap_corrector, morph_systems, mopt);
    group_morph = write_morph_outputs(folder, "group_morph/", prepared[0], prepared[1], pm,
                                      pipeline, false, c.figures);
    if (o.figures)
      write_growth_maps_figure(prepared[0].mesh.mesh, pm.morph,
                               "group means: " + ends[0].label + " → " + ends[1].label,
                               folder.file("figures/group_growth"), 8, c.figures);
  }

  if (o.figures) {
    const FiguresConfig& fc = c.figures;
    // 1. The mean shape with its mesh and landmarks, and the registered specimens around it.
    {
      viz::Figure fig(figure_options(
          fc, {.width = 1100,
               .height = 520,
               .cols = 2,
               .title = "elastic mean of " + std::to_string(n) + " specimens (" +
                        std::to_string(tmpl.mean.iterations) + " Karcher updates)"}));
      viz::Panel& a = fig.panel(0);
      a.set_title("template mesh (" + std::to_string(mesh.n_faces()) + " faces)");
      a.mesh_wireframe(mesh, {.color = viz::colors::grey, .width = 0.5},
                       viz::colors::light_grey.with_alpha(0.5));
      a.outline(tmpl.specimen->outline.points, {.color = viz::colors::black, .width = 2.0});
      if (mean_lm.rows() > 0) a.landmarks(mean_lm);
      viz::Panel& b = fig.panel(1);
      b.set_title("registered specimens and the mean");
      for (int i = 0; i < n; ++i)
        b.outline(
            aligned_outline(tmpl.mean, tmpl.mean.shapes[static_cast<size_t>(i)], shapes[i].curve),
            {.color = viz::category_color(label_codes[i]).with_alpha(0.45), .width = 0.8});
      b.outline(tmpl.specimen->outline.points, {.color = viz::colors::black, .width = 2.5});
      fig.save_formats(folder.file("figures/mean_shape"), fc.formats);
    }
    // 2. The morphospace: PC1-PC2 scatter, hulls per label, shapes at ±2 sd of PC1 and PC2.
    const int pcs = static_cast<int>(space.joint.scores.cols());
    std::vector<std::vector<ReconstructedShape>> ends(static_cast<size_t>(std::min(pcs, 3)));
    for (int pc = 0; pc < static_cast<int>(ends.size()); ++pc)
      for (double sd : {-2.0, 2.0})
        ends[pc].push_back(reconstruct_shape(tmpl, along_component(space, pc, sd), systems));
    if (pcs >= 2) {
      viz::Figure fig(
          figure_options(fc, {.width = 1100,
                              .height = 760,
                              .rows = 2,
                              .cols = 3,
                              .title = "morphospace (joint PCA, β = " + num(o.beta) + ")"}));
      viz::Panel& s = fig.panel(0, 0);
      auto pct = [](double r) {
        return std::to_string(static_cast<int>(std::lround(100 * r))) + " %";
      };
      s.set_axes(true).set_grid(true);
      s.set_x_label("PC1 (" + pct(space.joint.ratio(0)) + ")");
      s.set_y_label("PC2 (" + pct(space.joint.ratio(1)) + ")");
      for (size_t g = 0; g < groups.size(); ++g) {
        std::vector<Vec2> pts;
        for (int i : groups[g].members)
          pts.emplace_back(space.joint.scores(i, 0), space.joint.scores(i, 1));
        const Points2 hull = convex_hull(pts);
        if (hull.rows() >= 3)
          s.polygon(
              hull, viz::category_color(label_codes[groups[g].members[0]]).with_alpha(0.15),
              {.color = viz::category_color(label_codes[groups[g].members[0]]), .width = 1.0});
      }
      Points2 xy(n, 2);
      for (int i = 0; i < n; ++i) xy.row(i) << space.joint.scores(i, 0), space.joint.scores(i, 1);
      for (size_t g = 0; g < groups.size(); ++g) {
        const int code = label_codes[groups[g].members[0]];
        Points2 pts(static_cast<Eigen::Index>(groups[g].members.size()), 2);
        for (size_t k = 0; k < groups[g].members.size(); ++k)
          pts.row(static_cast<Eigen::Index>(k)) = xy.row(groups[g].members[k]);
        s.points(pts, viz::category_marker_style(code, viz::category_color(code), 8.0));
      }
      // The label legend goes into the variance panel below (its upper right is empty once the
      // curve has dropped): beside the scatter it took half of the cell's width and squeezed
      // the PC1 axis.
      s.set_legend(viz::LegendPosition::None);
      const double sd1 = std::sqrt(space.joint.variance(0)),
                   sd2 = std::sqrt(space.joint.variance(1));
      s.vline(-2 * sd1).vline(2 * sd1).hline(-2 * sd2).hline(2 * sd2);
      fig.panel(0, 0).set_title("PC scores (lines: ±2 sd)");
      // The shapes at the axis ends, coloured by |μ| of the reconstructed interior.
      const viz::ColorScale mu_scale{viz::colormap_by_name(fc.colormap), 0.0, 0.5};
      const int slots[4][2] = {{0, 1}, {0, 2}, {1, 1}, {1, 2}};
      const char* names_end[4] = {"PC1 −2 sd", "PC1 +2 sd", "PC2 −2 sd", "PC2 +2 sd"};
      for (int e = 0; e < 4; ++e) {
        const ReconstructedShape& r = ends[static_cast<size_t>(e / 2)][static_cast<size_t>(e % 2)];
        TriMesh shown = mesh;
        shown.vertices = r.vertices;
        viz::Panel& p = fig.panel(slots[e][0], slots[e][1]);
        p.set_title(names_end[e]);
        p.mesh(shown, r.mu.cwiseAbs(), mu_scale, {.width = 0});
        p.outline(tmpl.specimen->outline.points,
                  {.color = viz::colors::grey, .width = 1.0, .dash = {4, 3}});
        p.outline(r.boundary, {.color = viz::colors::black, .width = 1.5});
        if (r.landmarks.rows() > 0) p.landmarks(r.landmarks);
      }
      // Panel (1,0): variance explained.
      viz::Panel& v = fig.panel(1, 0);
      v.set_axes(true)
          .set_grid(true)
          .set_x_label("component")
          .set_y_label("variance explained (%)");
      Eigen::VectorXd xs(space.joint.ratio.size()), ys(space.joint.ratio.size());
      for (Eigen::Index a = 0; a < xs.size(); ++a)
        xs(a) = a + 1, ys(a) = 100 * space.joint.ratio(a);
      v.line(xs, ys, {.color = viz::colors::blue, .width = 2.0});
      v.points(Points2((Points2(xs.size(), 2) << xs, ys).finished()), {.size = 6});
      v.add_legend_entry({"PC scores, by label", std::nullopt, std::nullopt, true});
      for (size_t g = 0; g < groups.size(); ++g) {
        const int code = label_codes[groups[g].members[0]];
        v.add_legend_entry({groups[g].label, std::nullopt,
                            viz::category_marker_style(code, viz::category_color(code), 8.0),
                            false});
      }
      v.set_legend(viz::LegendPosition::TopRight);
      fig.colorbar(mu_scale, "|μ|", viz::Extend::Max);
      fig.save_formats(folder.file("figures/morphospace"), fc.formats);
    }
    // 3. PC deformation fields: log2 of the area change template → shape at ±2 sd.
    if (!ends.empty()) {
      const int rows = static_cast<int>(ends.size());
      viz::Figure fig(figure_options(fc, {.width = 820,
                                          .height = 60 + 300.0 * rows,
                                          .rows = rows,
                                          .cols = 2,
                                          .title = "deformation along the principal components: "
                                                   "log₂ area change from the mean"}));
      std::vector<Eigen::VectorXd> fields;
      std::vector<double> magnitudes;
      double range = 0.0;
      for (int pc = 0; pc < rows; ++pc)
        for (int e = 0; e < 2; ++e) {
          const MorphTransition t = growth_fields(mesh.faces, mesh.vertices, ends[pc][e].vertices);
          Eigen::VectorXd l = t.area_change.unaryExpr([](double a) {
            return a > 0 && std::isfinite(a) ? std::log2(a)
                                             : std::numeric_limits<double>::quiet_NaN();
          });
          for (Eigen::Index f = 0; f < l.size(); ++f)
            if (std::isfinite(l(f))) magnitudes.push_back(std::abs(l(f)));
          fields.push_back(l);
        }
      // One symmetric scale: the 99th percentile of |log2 Δ_A| (a few sliver faces at the
      // boundary would otherwise wash out the field), values beyond it extend.
      if (!magnitudes.empty()) {
        const size_t q = static_cast<size_t>(0.99 * static_cast<double>(magnitudes.size() - 1));
        std::nth_element(magnitudes.begin(), magnitudes.begin() + static_cast<long>(q),
                         magnitudes.end());
        range = magnitudes[q];
      }
      range = std::max(range, 1e-3);
      const viz::ColorScale scale =
          viz::ColorScale::centered(0.0, range, viz::colormap_by_name(fc.diverging));
      for (int pc = 0; pc < rows; ++pc)
        for (int e = 0; e < 2; ++e) {
          TriMesh shown = mesh;
          shown.vertices = ends[pc][e].vertices;
          viz::Panel& p = fig.panel(pc, e);
          p.set_title("PC" + std::to_string(pc + 1) + (e == 0 ? " −2 sd" : " +2 sd") + " (" +
                      std::to_string(static_cast<int>(std::lround(100 * space.joint.ratio(pc)))) +
                      " %)");
          p.mesh(shown, fields[static_cast<size_t>(2 * pc + e)], scale, {.width = 0});
          p.outline(tmpl.specimen->outline.points,
                    {.color = viz::colors::grey, .width = 1.0, .dash = {4, 3}});
          p.outline(ends[pc][e].boundary, {.color = viz::colors::black, .width = 1.5});
        }
      fig.share_bounds();
      fig.colorbar(scale, "log₂ Δ_A (area change from the mean)", viz::Extend::Both);
      fig.save_formats(folder.file("figures/pc_deformations"), fc.formats);
    }
  }

  summary.total_seconds = seconds_since(start_all);
  nlohmann::json j;
  j["specimens"] = n;
  j["karcher"] = {{"iterations", tmpl.mean.iterations},
                  {"converged", tmpl.mean.converged},
                  {"status", summary.karcher_status},
                  {"gradient_norm", tmpl.mean.gradient_norm},
                  {"vertical_norm", tmpl.mean.vertical_norm},
                  {"noise_floor", tmpl.mean.noise_floor},
                  {"noise_factor", k.noise_factor},
                  {"cost", tmpl.mean.cost},
                  {"tolerance", o.tolerance}};
  j["template_mesh"] = {{"vertices", mesh.n_vertices()},
                        {"faces", mesh.n_faces()},
                        {"landmarks", mesh.landmark_vertices.size()}};
  j["mean_d_fda"] = summary.mean_d_fda;
  j["mean_d_qc"] = summary.mean_d_qc;
  j["non_bijective_maps"] = summary.non_bijective_maps;
  j["beta"] = o.beta;
  j["variance_ratio"] = {
      {"joint", std::vector<double>(space.joint.ratio.data(),
                                    space.joint.ratio.data() + space.joint.ratio.size())},
      {"boundary", std::vector<double>(space.boundary.ratio.data(),
                                       space.boundary.ratio.data() + space.boundary.ratio.size())},
      {"interior", std::vector<double>(space.interior.ratio.data(),
                                       space.interior.ratio.data() + space.interior.ratio.size())}};
  j["statistics"] = stats;
  if (!group_morph.is_null()) j["group_morph"] = group_morph;
  j["seconds"] = {{"karcher_mean", summary.karcher_seconds},
                  {"maps", summary.maps_seconds},
                  {"total", summary.total_seconds}};
  write_file_atomic(folder.file("summary.json"), j.dump(2) + "\n");
  folder.log("template: " + std::to_string(n) + " specimens, " +
             std::to_string(tmpl.mean.iterations) + " Karcher updates, mean d_FDA " +
             num(summary.mean_d_fda) + ", mean d_QC " + num(summary.mean_d_qc) + ", joint PC1 " +
             num(summary.joint_pc1_ratio));
  return summary;
}

}  // namespace fdaqc
