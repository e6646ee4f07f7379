#include "fdaqc/analysis/matrices.h"

#include "fdaqc/core/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include "fdaqc/core/errors.h"

namespace fdaqc::analysis {
namespace {

std::string entry_name(Eigen::Index i, Eigen::Index j) {
  return "(" + std::to_string(i) + "," + std::to_string(j) + ")";
}

std::string format_double(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

void require_square(const Eigen::MatrixXd& m, const std::string& what) {
  if (m.rows() != m.cols())
    throw InputError(what + ": matrix must be square, got " + std::to_string(m.rows()) + " by " +
                     std::to_string(m.cols()));
}

std::string quote_csv(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// Splits one CSV record (RFC 4180 quoting, no embedded line breaks across getline calls).
std::vector<std::string> split_csv(const std::string& line, const std::string& where) {
  std::vector<std::string> fields;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  if (quoted) throw IOError(where + ": unterminated quoted field");
  fields.push_back(cur);
  return fields;
}

}  // namespace

void require_finite(const Eigen::MatrixXd& m, const std::string& what) {
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      if (!std::isfinite(m(i, j)))
        throw InputError(what + ": entry " + entry_name(i, j) + " is " +
                         (std::isnan(m(i, j)) ? "NaN" : "infinite"));
}

void require_dissimilarity(const Eigen::MatrixXd& d, const std::string& what) {
  require_square(d, what);
  if (d.rows() < 1) throw InputError(what + ": empty matrix");
  require_finite(d, what);
  const double tol = 1e-12 * std::max(1.0, d.cwiseAbs().maxCoeff());
  const Eigen::Index n = d.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (std::abs(d(i, i)) > tol)
      throw InputError(what + ": diagonal entry " + entry_name(i, i) + " = " +
                       format_double(d(i, i)) + " must be 0");
    for (Eigen::Index j = 0; j < n; ++j) {
      if (d(i, j) < -tol)
        throw InputError(what + ": entry " + entry_name(i, j) + " = " + format_double(d(i, j)) +
                         " is negative; dissimilarities must be >= 0");
      if (std::abs(d(i, j) - d(j, i)) > tol)
        throw InputError(what + ": matrix is not symmetric: entry " + entry_name(i, j) + " = " +
                         format_double(d(i, j)) + " but " + entry_name(j, i) + " = " +
                         format_double(d(j, i)));
    }
  }
}

Eigen::MatrixXd symmetrise(const Eigen::MatrixXd& directed) {
  require_square(directed, "symmetrise");
  const Eigen::Index n = directed.rows();
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      if (i == j) continue;
      if (!std::isfinite(directed(i, j)))
        throw InputError("symmetrise: entry " + entry_name(i, j) + " is " +
                         (std::isnan(directed(i, j)) ? "NaN" : "infinite"));
      out(i, j) = 0.5 * (directed(i, j) + directed(j, i));
    }
  return out;
}

double robust_scale(const Eigen::MatrixXd& d) {
  require_square(d, "robust_scale");
  require_finite(d, "robust_scale");
  std::vector<double> positive;
  for (Eigen::Index i = 0; i < d.rows(); ++i)
    for (Eigen::Index j = i + 1; j < d.cols(); ++j)
      if (d(i, j) > 0.0) positive.push_back(d(i, j));
  if (positive.empty())
    throw InputError(
        "robust_scale: the matrix has no positive off-diagonal entry, so the median scale of "
        "docs/method.md §7 is undefined (all specimens identical under this metric?)");
  std::sort(positive.begin(), positive.end());
  const std::size_t m = positive.size();
  return m % 2 ? positive[m / 2] : 0.5 * (positive[m / 2 - 1] + positive[m / 2]);
}

Eigen::MatrixXd robust_normalise(const Eigen::MatrixXd& d) { return d / robust_scale(d); }

Eigen::MatrixXd fuse(const Eigen::MatrixXd& fda_normalised, const Eigen::MatrixXd& qc_normalised,
                     double beta) {
  if (!(beta >= 0.0 && beta <= 1.0))
    throw InputError("fuse: beta = " + format_double(beta) + " must lie in [0, 1]");
  require_square(fda_normalised, "fuse (D_FDA)");
  require_square(qc_normalised, "fuse (D_QC)");
  if (fda_normalised.rows() != qc_normalised.rows())
    throw InputError("fuse: D_FDA is " + std::to_string(fda_normalised.rows()) +
                     " by n but D_QC is " + std::to_string(qc_normalised.rows()) + " by n");
  require_finite(fda_normalised, "fuse (D_FDA)");
  require_finite(qc_normalised, "fuse (D_QC)");
  return beta * fda_normalised + (1.0 - beta) * qc_normalised;
}

void write_matrix_csv(const LabelledMatrix& m, const std::filesystem::path& path) {
  require_square(m.values, "write_matrix_csv");
  if (static_cast<Eigen::Index>(m.ids.size()) != m.values.rows())
    throw InputError("write_matrix_csv: " + std::to_string(m.ids.size()) + " ids for a " +
                     std::to_string(m.values.rows()) + " by n matrix");
  require_finite(m.values, "write_matrix_csv '" + path.string() + "'");
  std::ostringstream s;
  s << "id";
  for (const auto& id : m.ids) s << ',' << quote_csv(id);
  s << '\n';
  for (Eigen::Index i = 0; i < m.values.rows(); ++i) {
    s << quote_csv(m.ids[i]);
    for (Eigen::Index j = 0; j < m.values.cols(); ++j) s << ',' << format_double(m.values(i, j));
    s << '\n';
  }
  write_file_atomic(path, s.str());
}

LabelledMatrix read_matrix_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw IOError("cannot open matrix file '" + path.string() + "'");
  const std::string file = path.string();
  std::string line;
  if (!std::getline(in, line)) throw IOError(file + ":1: empty matrix file");
  auto header = split_csv(line, file + ":1");
  if (header.empty() || header[0] != "id") throw IOError(file + ":1: header must start with 'id'");
  LabelledMatrix m;
  m.ids.assign(header.begin() + 1, header.end());
  const auto n = static_cast<Eigen::Index>(m.ids.size());
  m.values.resize(n, n);
  Eigen::Index row = 0;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const std::string where = file + ":" + std::to_string(line_no);
    auto fields = split_csv(line, where);
    if (row >= n) throw IOError(where + ": more rows than the " + std::to_string(n) + " columns");
    if (static_cast<Eigen::Index>(fields.size()) != n + 1)
      throw IOError(where + ": expected " + std::to_string(n + 1) + " fields, got " +
                    std::to_string(fields.size()));
    if (fields[0] != m.ids[row])
      throw IOError(where + ": row name '" + fields[0] + "' differs from column name '" +
                    m.ids[row] + "'");
    for (Eigen::Index j = 0; j < n; ++j) {
      const std::string& f = fields[j + 1];
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      if (f.empty() || end == f.c_str() || *end != '\0')
        throw IOError(where + ": field " + std::to_string(j + 1) + " '" + f + "' is not a number");
      if (!std::isfinite(v))
        throw InputError(where + ": entry " + entry_name(row, j) + " is " +
                         (std::isnan(v) ? "NaN" : "infinite"));
      m.values(row, j) = v;
    }
    ++row;
  }
  if (row != n)
    throw IOError(file + ": " + std::to_string(row) + " rows for " + std::to_string(n) +
                  " columns");
  return m;
}

}  // namespace fdaqc::analysis
