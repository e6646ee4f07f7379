#include "fdaqc/io/landmark_csv.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/options.h"
#include "fdaqc/io/csv.h"
#include "io_util.h"

namespace fdaqc::io {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A coordinate field: nullopt for a missing value, else a finite number.
std::optional<double> coordinate(const CsvTable& table, const CsvRow& row, size_t col,
                                 const std::string& what) {
  const std::string& f = row.fields[col];
  if (is_missing_token(f)) return std::nullopt;
  double v = 0.0;
  if (!parse_number(f, v))
    throw InputError(table.where(row) + ": " + what + " value " + detail::quoted(f) +
                     " is not a number");
  if (!std::isfinite(v))
    throw InputError(table.where(row) + ": non-finite " + what + " coordinate " +
                     detail::quoted(f));
  return v;
}

int resolve_id_column(const CsvTable& table, const LandmarkCsvOptions& options,
                      const std::vector<int>& taken) {
  if (!options.id_column.empty()) {
    const int c = table.column(options.id_column);
    if (c < 0)
      throw InputError(detail::at_line(table.file, table.header_line) +
                       ": header has no id column " + detail::quoted(options.id_column));
    return c;
  }
  for (const auto& name : id_column_names()) {
    const int c = table.column(name);
    if (c >= 0 && std::find(taken.begin(), taken.end(), c) == taken.end()) return c;
  }
  for (int c = 0; c < static_cast<int>(table.header.size()); ++c)
    if (std::find(taken.begin(), taken.end(), c) == taken.end()) return c;
  return -1;
}

/// Parses "x12" / "Y3" into (axis, index); false for other names.
bool coordinate_column(const std::string& name, char& axis, int& index) {
  if (name.size() < 2) return false;
  const char a = static_cast<char>(std::tolower(static_cast<unsigned char>(name[0])));
  if (a != 'x' && a != 'y') return false;
  for (size_t i = 1; i < name.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) return false;
  axis = a;
  return detail::parse_int(std::string_view(name).substr(1), index);
}

int base_from(const std::string& option, int smallest, const std::string& where) {
  if (option == "0") return 0;
  if (option == "1") return 1;
  if (smallest == 0 || smallest == 1) return smallest;
  throw InputError(where + ": landmark indices start at " + std::to_string(smallest) +
                   "; expected 0 or 1 (set index_base)");
}

void check_row_width(const CsvTable& table, const CsvRow& row, size_t expected) {
  if (row.fields.size() != expected) {
    std::ostringstream s;
    s << table.where(row) << ": expected " << expected << " columns, got " << row.fields.size();
    throw InputError(s.str());
  }
}

Landmarks make_landmarks(const std::vector<std::optional<Vec2>>& pts) {
  Landmarks lm;
  lm.points.resize(static_cast<Eigen::Index>(pts.size()), 2);
  lm.missing.assign(pts.size(), false);
  for (size_t k = 0; k < pts.size(); ++k) {
    if (pts[k]) {
      lm.points.row(static_cast<Eigen::Index>(k)) = pts[k]->transpose();
    } else {
      lm.points.row(static_cast<Eigen::Index>(k)).setConstant(kNaN);
      lm.missing[k] = true;
    }
  }
  return lm;
}

std::vector<NamedLandmarks> read_wide(const CsvTable& table, int id_col,
                                      const std::vector<int>& x_cols,
                                      const std::vector<int>& y_cols, size_t expected) {
  std::vector<NamedLandmarks> out;
  std::map<std::string, int> seen;
  for (const CsvRow& row : table.rows) {
    check_row_width(table, row, expected);
    const std::string id = row.fields[static_cast<size_t>(id_col)];
    if (id.empty()) throw InputError(table.where(row) + ": empty specimen id");
    auto [it, inserted] = seen.emplace(id, row.line);
    if (!inserted)
      throw InputError(table.where(row) + ": duplicate specimen " + detail::quoted(id) +
                       " (first at line " + std::to_string(it->second) + ")");
    std::vector<std::optional<Vec2>> pts;
    for (size_t k = 0; k < x_cols.size(); ++k) {
      const std::string name = "landmark " + std::to_string(k);
      const auto x = coordinate(table, row, static_cast<size_t>(x_cols[k]), name + " x");
      const auto y = coordinate(table, row, static_cast<size_t>(y_cols[k]), name + " y");
      if (x && y)
        pts.emplace_back(Vec2(*x, *y));
      else
        pts.emplace_back(std::nullopt);
    }
    out.push_back({id, make_landmarks(pts), row.line});
  }
  return out;
}

std::vector<NamedLandmarks> read_long(const CsvTable& table, int id_col, int k_col, int x_col,
                                      int y_col, size_t expected,
                                      const LandmarkCsvOptions& options) {
  struct Entry {
    int line;
    std::vector<std::pair<int, std::optional<Vec2>>> pts;  // (k, point)
  };
  std::vector<std::string> order;
  std::map<std::string, Entry> by_id;
  int smallest = std::numeric_limits<int>::max();
  for (const CsvRow& row : table.rows) {
    check_row_width(table, row, expected);
    const std::string id = row.fields[static_cast<size_t>(id_col)];
    if (id.empty()) throw InputError(table.where(row) + ": empty specimen id");
    auto it = by_id.find(id);
    if (it == by_id.end()) {
      order.push_back(id);
      it = by_id.emplace(id, Entry{row.line, {}}).first;
    }
    int k = static_cast<int>(it->second.pts.size());
    if (k_col >= 0) {
      const std::string& f = row.fields[static_cast<size_t>(k_col)];
      if (!detail::parse_int(f, k) || k < 0)
        throw InputError(table.where(row) + ": landmark index " + detail::quoted(f) +
                         " is not a non-negative integer");
      smallest = std::min(smallest, k);
    }
    const auto x = coordinate(table, row, static_cast<size_t>(x_col), "x");
    const auto y = coordinate(table, row, static_cast<size_t>(y_col), "y");
    it->second.pts.emplace_back(k, x && y ? std::optional<Vec2>(Vec2(*x, *y)) : std::nullopt);
  }
  const int base =
      k_col >= 0 && !table.rows.empty() ? base_from(options.index_base, smallest, table.file) : 0;
  std::vector<NamedLandmarks> out;
  for (const auto& id : order) {
    const Entry& e = by_id.at(id);
    const size_t n = e.pts.size();
    std::vector<std::optional<Vec2>> pts(n);
    std::vector<bool> filled(n, false);
    for (const auto& [k_file, p] : e.pts) {
      const int k = k_file - base;
      if (k < 0 || static_cast<size_t>(k) >= n)
        throw InputError(table.file + ": specimen " + detail::quoted(id) + " has " +
                         std::to_string(n) + " landmark rows but an index " +
                         std::to_string(k_file) + " (indices must run from " +
                         std::to_string(base) + " without gaps)");
      if (filled[static_cast<size_t>(k)])
        throw InputError(table.file + ": specimen " + detail::quoted(id) + ": landmark " +
                         std::to_string(k_file) + " appears twice");
      filled[static_cast<size_t>(k)] = true;
      pts[static_cast<size_t>(k)] = p;
    }
    out.push_back({id, make_landmarks(pts), e.line});
  }
  return out;
}

}  // namespace

std::vector<NamedLandmarks> read_landmarks_csv(const std::filesystem::path& path,
                                               const LandmarkCsvOptions& options) {
  config::validate_options(options);
  const CsvTable table = read_csv(path);
  if (table.rows.empty()) throw InputError(table.file + ": no landmark rows in the file");

  if (table.has_header()) {
    const size_t expected = table.header.size();
    const int x = table.column("x"), y = table.column("y");
    if (x >= 0 && y >= 0) {
      int k = -1;
      for (const char* name : {"k", "landmark", "landmark_idx", "lm", "index"})
        if ((k = table.column(name)) >= 0) break;
      const int id = resolve_id_column(table, options, {x, y, k});
      if (id < 0) throw InputError(table.file + ": no specimen id column");
      return read_long(table, id, k, x, y, expected, options);
    }
    std::map<int, int> xs, ys;  // landmark index -> column
    for (int c = 0; c < static_cast<int>(expected); ++c) {
      char axis;
      int index;
      if (coordinate_column(table.header[static_cast<size_t>(c)], axis, index))
        (axis == 'x' ? xs : ys)[index] = c;
    }
    if (xs.empty())
      throw InputError(detail::at_line(table.file, table.header_line) +
                       ": header has neither x,y columns (long format) nor x1,y1,... (wide)");
    const int smallest = xs.begin()->first;
    const int base =
        base_from(options.index_base, smallest, detail::at_line(table.file, table.header_line));
    std::vector<int> x_cols, y_cols, taken;
    if (smallest != base)
      throw InputError(detail::at_line(table.file, table.header_line) +
                       ": landmark columns start at x" + std::to_string(smallest) +
                       " but index_base is " + options.index_base);
    int expect = base;
    for (const auto& [index, col] : xs) {
      if (index != expect)
        throw InputError(detail::at_line(table.file, table.header_line) +
                         ": landmark columns jump from x" + std::to_string(expect - 1) + " to x" +
                         std::to_string(index));
      auto yit = ys.find(index);
      if (yit == ys.end())
        throw InputError(detail::at_line(table.file, table.header_line) + ": column x" +
                         std::to_string(index) + " has no matching y" + std::to_string(index));
      x_cols.push_back(col);
      y_cols.push_back(yit->second);
      taken.push_back(col);
      taken.push_back(yit->second);
      ++expect;
    }
    if (ys.size() != xs.size())
      throw InputError(detail::at_line(table.file, table.header_line) +
                       ": y columns without matching x columns");
    const int id = resolve_id_column(table, options, taken);
    if (id < 0) throw InputError(table.file + ": no specimen id column");
    return read_wide(table, id, x_cols, y_cols, expected);
  }

  if (!options.id_column.empty())
    throw InputError(table.file + ": id column " + detail::quoted(options.id_column) +
                     " requested but the file has no header");
  const size_t n = table.rows.front().fields.size();
  if (n == 4) return read_long(table, 0, 1, 2, 3, n, options);
  if (n >= 3 && n % 2 == 1) {
    std::vector<int> x_cols, y_cols;
    for (size_t c = 1; c + 1 < n; c += 2) {
      x_cols.push_back(static_cast<int>(c));
      y_cols.push_back(static_cast<int>(c + 1));
    }
    return read_wide(table, 0, x_cols, y_cols, n);
  }
  throw InputError(table.where(table.rows.front()) + ": " + std::to_string(n) +
                   " columns without a header: expected 4 (id,k,x,y) or an odd number "
                   "(id,x1,y1,...)");
}

NamedLandmarks read_landmark_csv(const std::filesystem::path& path, const std::string& id,
                                 const LandmarkCsvOptions& options) {
  std::vector<NamedLandmarks> all = read_landmarks_csv(path, options);
  if (id.empty()) {
    if (all.size() != 1)
      throw InputError(path.string() + ": holds " + std::to_string(all.size()) +
                       " specimens; name one (file.csv#id)");
    return std::move(all.front());
  }
  for (auto& s : all)
    if (s.id == id) return std::move(s);
  throw InputError(path.string() + ": no landmarks for specimen " + detail::quoted(id));
}

void write_landmarks_csv(const std::filesystem::path& path,
                         const std::vector<NamedLandmarks>& specimens) {
  std::ostringstream s;
  s.precision(17);
  s << "id,k,x,y\n";
  for (const auto& sp : specimens)
    for (Eigen::Index k = 0; k < sp.landmarks.size(); ++k) {
      const bool missing = (static_cast<size_t>(k) < sp.landmarks.missing.size() &&
                            sp.landmarks.missing[static_cast<size_t>(k)]) ||
                           !sp.landmarks.points.row(k).allFinite();
      s << csv_field(sp.id) << ',' << k << ',';
      if (missing)
        s << "NA,NA\n";
      else
        s << sp.landmarks.points(k, 0) << ',' << sp.landmarks.points(k, 1) << '\n';
    }
  write_file_atomic(path, s.str());
}

std::map<std::string, std::vector<int>> read_outline_landmark_indices_csv(
    const std::filesystem::path& path, const LandmarkCsvOptions& options) {
  config::validate_options(options);
  const CsvTable table = read_csv(path, CsvHeader::kYes);
  int p = -1, k = -1;
  for (const char* name : {"point_idx", "point", "vertex", "index"})
    if ((p = table.column(name)) >= 0) break;
  for (const char* name : {"landmark_idx", "landmark", "k"})
    if ((k = table.column(name)) >= 0) break;
  if (p < 0)
    throw InputError(detail::at_line(table.file, table.header_line) +
                     ": no point index column (point_idx, point, vertex or index)");
  const int id = resolve_id_column(table, options, {p, k});
  if (id < 0) throw InputError(table.file + ": no specimen id column");
  const int base = options.index_base == "1" ? 1 : 0;
  std::map<std::string, std::vector<std::pair<int, int>>> raw;  // id -> (order, point)
  std::map<std::string, int> first_line;
  std::map<std::string, std::set<int>> orders_seen;  // O(log n) duplicate test per row
  for (const CsvRow& row : table.rows) {
    check_row_width(table, row, table.header.size());
    const std::string& sid = row.fields[static_cast<size_t>(id)];
    auto& list = raw[sid];
    first_line.emplace(sid, row.line);
    int point = 0, order = static_cast<int>(list.size());
    // `point < base`, not `point - base < 0`: the subtraction overflows for INT_MIN.
    if (!detail::parse_int(row.fields[static_cast<size_t>(p)], point) || point < base)
      throw InputError(table.where(row) + ": point index " +
                       detail::quoted(row.fields[static_cast<size_t>(p)]) +
                       " is not a valid outline index");
    if (k >= 0 && !detail::parse_int(row.fields[static_cast<size_t>(k)], order))
      throw InputError(table.where(row) + ": landmark index " +
                       detail::quoted(row.fields[static_cast<size_t>(k)]) + " is not an integer");
    if (!orders_seen[sid].insert(order).second)
      throw InputError(table.where(row) + ": specimen " + detail::quoted(sid) + ": landmark " +
                       std::to_string(order) + " appears twice");
    list.emplace_back(order, point - base);
  }
  std::map<std::string, std::vector<int>> out;
  for (auto& [sid, list] : raw) {
    std::sort(list.begin(), list.end());
    auto& v = out[sid];
    for (const auto& [o, q] : list) v.push_back(q);
  }
  return out;
}

}  // namespace fdaqc::io
