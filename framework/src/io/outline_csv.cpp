#include "fdaqc/io/outline_csv.h"

#include <cmath>
#include <map>
#include <sstream>

#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/io/csv.h"
#include "io_util.h"

namespace fdaqc::io {

namespace {

struct Columns {
  int id = -1;
  int x = -1;
  int y = -1;
  size_t expected = 0;  ///< exact field count of every row
};

Columns resolve_columns(const CsvTable& table, const OutlineCsvOptions& options) {
  Columns c;
  if (table.has_header()) {
    c.expected = table.header.size();
    c.x = table.column(options.x_column);
    c.y = table.column(options.y_column);
    if (c.x < 0 || c.y < 0) {
      if (c.expected == 2) {
        c.x = 0, c.y = 1;
      } else if (c.expected == 3) {
        c.id = 0, c.x = 1, c.y = 2;
      } else {
        throw InputError(detail::at_line(table.file, table.header_line) + ": header has no " +
                         detail::quoted(c.x < 0 ? options.x_column : options.y_column) +
                         " column (columns are found by name when there are more than 3)");
      }
    }
    if (!options.id_column.empty()) {
      c.id = table.column(options.id_column);
      if (c.id < 0)
        throw InputError(detail::at_line(table.file, table.header_line) +
                         ": header has no id column " + detail::quoted(options.id_column));
    } else if (c.id < 0) {
      for (const auto& name : id_column_names()) {
        const int col = table.column(name);
        if (col >= 0 && col != c.x && col != c.y) {
          c.id = col;
          break;
        }
      }
      if (c.id < 0 && c.expected >= 3)
        for (int col = 0; col < static_cast<int>(c.expected); ++col)
          if (col != c.x && col != c.y) {
            c.id = col;
            break;
          }
    }
    return c;
  }
  if (table.rows.empty()) return c;
  const size_t n = table.rows.front().fields.size();
  if (!options.id_column.empty())
    throw InputError(table.file + ": id column " + detail::quoted(options.id_column) +
                     " requested but the file has no header");
  if (n == 2) {
    c.x = 0, c.y = 1;
  } else if (n == 3) {
    c.id = 0, c.x = 1, c.y = 2;
  } else {
    throw InputError(table.where(table.rows.front()) +
                     ": expected 2 columns (x,y) or 3 (id,x,y), got " + std::to_string(n));
  }
  c.expected = n;
  return c;
}

double coordinate(const CsvTable& table, const CsvRow& row, int col, const char* axis) {
  const std::string& f = row.fields[static_cast<size_t>(col)];
  double v = 0.0;
  if (is_missing_token(f) && !detail::iequals(detail::trim(f), "nan"))
    throw InputError(table.where(row) + ": missing " + axis + " value");
  if (!parse_number(f, v))
    throw InputError(table.where(row) + ": " + axis + " value " + detail::quoted(f) +
                     " is not a number");
  if (!std::isfinite(v))
    throw InputError(table.where(row) + ": non-finite " + axis + " coordinate " +
                     detail::quoted(f));
  return v;
}

}  // namespace

std::vector<NamedOutline> read_outlines_csv(const std::filesystem::path& path,
                                            const OutlineCsvOptions& options) {
  const CsvTable table = read_csv(path);
  const Columns cols = resolve_columns(table, options);
  if (table.rows.empty()) throw InputError(table.file + ": no outline points in the file");

  std::vector<NamedOutline> shapes;
  std::vector<std::vector<Vec2>> points;
  std::map<std::string, size_t> index_of;
  const std::string stem = path.stem().string();
  for (const CsvRow& row : table.rows) {
    if (row.fields.size() != cols.expected) {
      std::ostringstream s;
      s << table.where(row) << ": expected " << cols.expected << " columns, got "
        << row.fields.size();
      throw InputError(s.str());
    }
    const std::string id = cols.id >= 0 ? row.fields[static_cast<size_t>(cols.id)] : stem;
    if (cols.id >= 0 && id.empty()) throw InputError(table.where(row) + ": empty shape id");
    const double x = coordinate(table, row, cols.x, "x");
    const double y = coordinate(table, row, cols.y, "y");
    auto it = index_of.find(id);
    if (it == index_of.end()) {
      index_of.emplace(id, shapes.size());
      shapes.push_back({id, {}, row.line});
      points.emplace_back();
    } else if (it->second + 1 != shapes.size()) {
      throw InputError(table.where(row) + ": the rows of shape " + detail::quoted(id) +
                       " are not contiguous (the shape started at line " +
                       std::to_string(shapes[it->second].first_line) + ")");
    }
    points.back().emplace_back(x, y);
  }
  for (size_t s = 0; s < shapes.size(); ++s) {
    Points2 p(static_cast<Eigen::Index>(points[s].size()), 2);
    for (size_t i = 0; i < points[s].size(); ++i)
      p.row(static_cast<Eigen::Index>(i)) = points[s][i];
    shapes[s].curve.points = std::move(p);
  }
  return shapes;
}

NamedOutline read_outline_csv(const std::filesystem::path& path, const std::string& id,
                              const OutlineCsvOptions& options) {
  std::vector<NamedOutline> shapes = read_outlines_csv(path, options);
  if (id.empty()) {
    if (shapes.size() != 1)
      throw InputError(path.string() + ": holds " + std::to_string(shapes.size()) +
                       " shapes; name one (file.csv#id)");
    return std::move(shapes.front());
  }
  for (auto& s : shapes)
    if (s.id == id) return std::move(s);
  std::string some;
  for (size_t i = 0; i < shapes.size() && i < 5; ++i) some += (i ? ", " : "") + shapes[i].id;
  if (shapes.size() > 5) some += ", ...";
  throw InputError(path.string() + ": no shape with id " + detail::quoted(id) + " (ids: " + some +
                   ")");
}

void write_outlines_csv(const std::filesystem::path& path,
                        const std::vector<NamedOutline>& shapes) {
  std::ostringstream s;
  s.precision(17);
  s << "id,x,y\n";
  for (const auto& shape : shapes)
    for (Eigen::Index i = 0; i < shape.curve.size(); ++i)
      s << csv_field(shape.id) << ',' << shape.curve.points(i, 0) << ',' << shape.curve.points(i, 1)
        << '\n';
  write_file_atomic(path, s.str());
}

}  // namespace fdaqc::io
