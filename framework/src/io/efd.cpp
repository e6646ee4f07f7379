// Elliptic Fourier descriptor tables as an outline source (io/efd.h).
#include "fdaqc/io/efd.h"

#include <cmath>
#include <map>

#include "fdaqc/core/errors.h"
#include "fdaqc/io/csv.h"
#include "io_util.h"

namespace fdaqc::io {

namespace {

/// Column `name` → (harmonic n, coefficient 0..3 for a,b,c,d); false if it is not of the form
/// [abcd]<n>.
bool coefficient_column(const std::string& name, int& n, int& k) {
  const std::string s = detail::lower(detail::trim(name));
  if (s.size() < 2) return false;
  const auto pos = std::string("abcd").find(s[0]);
  if (pos == std::string::npos) return false;
  int value = 0;
  if (!detail::parse_int(std::string_view(s).substr(1), value) || value < 0) return false;
  // Reject "a+1", "a 1" etc.: the digits must be the whole rest.
  for (size_t i = 1; i < s.size(); ++i)
    if (s[i] < '0' || s[i] > '9') return false;
  n = value;
  k = static_cast<int>(pos);
  return true;
}

}  // namespace

bool is_efd_table(const std::filesystem::path& path) {
  const CsvTable t = read_csv(path, CsvHeader::kYes);
  if (!t.has_header()) return false;
  for (const char* c : {"a1", "b1", "c1", "d1"})
    if (t.column(c) < 0) return false;
  return true;
}

std::vector<EfdRecord> read_efd_table(const std::filesystem::path& path) {
  const CsvTable t = read_csv(path, CsvHeader::kYes);
  const std::string file = path.string();
  if (!t.has_header())
    throw InputError(file + ": empty EFD table (expected a header id,a1,b1,c1,d1,...)");
  const std::string header_at = detail::at_line(t.file, t.header_line);
  int id_col = -1;
  // (harmonic, coefficient) → column; harmonic 0 holds a0 (k=0) and c0 (k=2).
  std::map<std::pair<int, int>, int> columns;
  int max_harmonic = 0;
  for (size_t c = 0; c < t.header.size(); ++c) {
    const std::string name = detail::lower(detail::trim(t.header[c]));
    int n = 0, k = 0;
    if (name == "id") {
      if (id_col >= 0) throw InputError(header_at + ": column 'id' appears twice");
      id_col = static_cast<int>(c);
      continue;
    }
    if (!coefficient_column(name, n, k) || (n == 0 && (k == 1 || k == 3)))
      throw InputError(header_at + ": unknown EFD column " + detail::quoted(t.header[c]) +
                       " (expected id, a0, c0 and a<n>,b<n>,c<n>,d<n> for n = 1, 2, ...)");
    if (!columns.emplace(std::make_pair(n, k), static_cast<int>(c)).second)
      throw InputError(header_at + ": column " + detail::quoted(t.header[c]) + " appears twice");
    max_harmonic = std::max(max_harmonic, n);
  }
  if (id_col < 0) throw InputError(header_at + ": EFD table has no 'id' column");
  if (max_harmonic == 0)
    throw InputError(header_at + ": EFD table has no harmonic columns (a1,b1,c1,d1,...)");
  for (int n = 1; n <= max_harmonic; ++n)
    for (int k = 0; k < 4; ++k)
      if (!columns.count({n, k}))
        throw InputError(header_at + ": EFD table has harmonics up to " +
                         std::to_string(max_harmonic) + " but no column " +
                         detail::quoted(std::string(1, "abcd"[k]) + std::to_string(n)));
  if (t.rows.empty()) throw InputError(file + ": EFD table has no rows");

  std::vector<EfdRecord> out;
  out.reserve(t.rows.size());
  std::map<std::string, int> seen;
  for (const CsvRow& row : t.rows) {
    const std::string where = t.where(row);
    if (row.fields.size() != t.header.size())
      throw InputError(where + ": expected " + std::to_string(t.header.size()) + " fields, got " +
                       std::to_string(row.fields.size()));
    EfdRecord r;
    r.id = row.fields[static_cast<size_t>(id_col)];
    r.line = row.line;
    if (r.id.empty()) throw InputError(where + ": empty id");
    auto [it, fresh] = seen.emplace(r.id, row.line);
    if (!fresh)
      throw InputError(where + ": duplicate id " + detail::quoted(r.id) + " (first at line " +
                       std::to_string(it->second) + ")");
    r.harmonics.resize(max_harmonic, 4);
    for (const auto& [key, col] : columns) {
      const std::string& field = row.fields[static_cast<size_t>(col)];
      double v = 0.0;
      if (!parse_number(field, v) || !std::isfinite(v))
        throw InputError(where + ": specimen " + detail::quoted(r.id) + ": column " +
                         detail::quoted(t.header[static_cast<size_t>(col)]) + ": " +
                         detail::quoted(field) + " is not a finite number");
      if (key.first == 0)
        r.constant(key.second == 0 ? 0 : 1) = v;
      else
        r.harmonics(key.first - 1, key.second) = v;
    }
    out.push_back(std::move(r));
  }
  return out;
}

ClosedCurve efd_outline(const EfdRecord& record, int n_points) {
  if (n_points < 3)
    throw InputError("efd_outline: need at least 3 points, got " + std::to_string(n_points));
  if (record.harmonics.rows() == 0)
    throw InputError("efd_outline: specimen " + detail::quoted(record.id) + " has no harmonics");
  ClosedCurve c;
  c.points.resize(n_points, 2);
  for (int k = 0; k < n_points; ++k) {
    const double t = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n_points);
    Vec2 p = record.constant;
    for (Eigen::Index n = 0; n < record.harmonics.rows(); ++n) {
      const double cn = std::cos(static_cast<double>(n + 1) * t);
      const double sn = std::sin(static_cast<double>(n + 1) * t);
      p.x() += record.harmonics(n, 0) * cn + record.harmonics(n, 1) * sn;
      p.y() += record.harmonics(n, 2) * cn + record.harmonics(n, 3) * sn;
    }
    c.points.row(k) = p.transpose();
  }
  return c;
}

}  // namespace fdaqc::io
