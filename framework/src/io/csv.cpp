#include "fdaqc/io/csv.h"

#include <cctype>

#include "fdaqc/core/errors.h"
#include "io_util.h"

namespace fdaqc::io {

namespace {

char detect_delimiter(std::string_view line) {
  // Quoted text may contain anything; look only outside quotes.
  bool in_quotes = false;
  bool tab = false;
  int commas = 0, semicolons = 0, decimal_commas = 0;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"') in_quotes = !in_quotes;
    if (in_quotes) continue;
    if (c == ',') {
      ++commas;
      const bool digit_before = i > 0 && std::isdigit(static_cast<unsigned char>(line[i - 1]));
      const bool digit_after =
          i + 1 < line.size() && std::isdigit(static_cast<unsigned char>(line[i + 1]));
      decimal_commas += digit_before && digit_after;
    }
    tab |= c == '\t';
    semicolons += c == ';';
  }
  // The European spreadsheet dialect: ';' between fields, ',' as the decimal mark.
  if (semicolons > 0 && commas == decimal_commas) return ';';
  if (commas) return ',';
  if (tab) return '\t';
  if (semicolons) return ';';
  return ' ';
}

/// "1,5" or "-0,25e3": a number written with a decimal comma.
bool is_decimal_comma_number(const std::string& f) {
  const size_t comma = f.find(',');
  if (comma == std::string::npos || f.find(',', comma + 1) != std::string::npos) return false;
  std::string dotted = f;
  dotted[comma] = '.';
  double v;
  return comma > 0 && std::isdigit(static_cast<unsigned char>(f[comma - 1])) &&
         detail::parse_double(dotted, v);
}

/// R's write.csv writes the row names as a first column with an empty header ("") holding
/// 1, 2, 3, ...: such a column is dropped, since nothing in it is data.
void drop_r_row_names(std::vector<std::string>& header, std::vector<CsvRow>& rows) {
  if (header.size() < 2 || !header[0].empty()) return;
  for (size_t k = 0; k < rows.size(); ++k)
    if (rows[k].fields.empty() || rows[k].fields[0] != std::to_string(k + 1)) return;
  header.erase(header.begin());
  for (auto& r : rows) r.fields.erase(r.fields.begin());
}

std::vector<std::string> split_fields(std::string_view line, char delimiter,
                                      const std::string& name, int line_no) {
  std::vector<std::string> fields;
  if (delimiter == ' ') {
    for (auto piece : detail::split_whitespace(line)) {
      std::string f(piece);
      if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = f.substr(1, f.size() - 2);
      fields.push_back(std::move(f));
    }
    return fields;
  }
  std::string current;
  bool in_quotes = false, was_quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          current.push_back('"');
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        current.push_back(c);
      }
    } else if (c == '"' && detail::trim(current).empty()) {
      in_quotes = true;
      was_quoted = true;
      current.clear();
    } else if (c == delimiter) {
      fields.push_back(was_quoted ? current : std::string(detail::trim(current)));
      current.clear();
      was_quoted = false;
    } else if (!(was_quoted && (c == ' ' || c == '\t'))) {
      current.push_back(c);
    }
  }
  if (in_quotes) throw IOError(detail::at_line(name, line_no) + ": unterminated quoted field");
  fields.push_back(was_quoted ? current : std::string(detail::trim(current)));
  return fields;
}

bool is_number(const std::string& s) {
  double v;
  return parse_number(s, v);
}

}  // namespace

int CsvTable::column(std::string_view name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (detail::iequals(header[i], name)) return static_cast<int>(i);
  return -1;
}

std::string CsvTable::where(const CsvRow& row) const { return detail::at_line(file, row.line); }

CsvTable parse_csv(std::string_view text, const std::string& name, CsvHeader header) {
  CsvTable table;
  table.file = name;
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF)
    text.remove_prefix(3);
  // Old Mac files end lines with CR alone: read them as lines, not as one huge line.
  std::string cr_lines;
  if (text.find('\n') == std::string_view::npos && text.find('\r') != std::string_view::npos) {
    cr_lines.assign(text);
    for (char& c : cr_lines)
      if (c == '\r') c = '\n';
    text = cr_lines;
  }
  std::vector<CsvRow> rows;
  bool delimiter_known = false;
  int line_no = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const std::string_view t = detail::trim(line);
    if (t.empty() || t.front() == '#') {
      if (end == text.size()) break;
      continue;
    }
    if (!delimiter_known) {
      table.delimiter = detect_delimiter(t);
      delimiter_known = true;
    }
    rows.push_back({line_no, split_fields(t, table.delimiter, name, line_no)});
    // Outside comma-separated files a comma in a number is a decimal mark (1,5 = 1.5).
    if (table.delimiter != ',')
      for (auto& f : rows.back().fields)
        if (is_decimal_comma_number(f)) f[f.find(',')] = '.';
    if (end == text.size()) break;
  }
  bool first_is_header = false;
  if (header == CsvHeader::kYes) {
    first_is_header = !rows.empty();
  } else if (header == CsvHeader::kAuto && !rows.empty()) {
    const auto& r0 = rows[0].fields;
    if (rows.size() == 1) {
      first_is_header = true;
      for (const auto& f : r0) first_is_header &= !is_number(f);
    } else {
      const auto& r1 = rows[1].fields;
      for (size_t c = 0; c < r0.size() && c < r1.size(); ++c)
        if (!is_number(r0[c]) && !is_missing_token(r0[c]) && is_number(r1[c]))
          first_is_header = true;
    }
  }
  if (first_is_header) {
    table.header = rows[0].fields;
    table.header_line = rows[0].line;
    rows.erase(rows.begin());
    drop_r_row_names(table.header, rows);
  }
  table.rows = std::move(rows);
  return table;
}

CsvTable read_csv(const std::filesystem::path& path, CsvHeader header) {
  return parse_csv(detail::read_text_file(path), path.string(), header);
}

bool parse_number(std::string_view field, double& out) { return detail::parse_double(field, out); }

bool is_missing_token(std::string_view field) {
  const auto t = detail::trim(field);
  return t.empty() || detail::iequals(t, "NA") || detail::iequals(t, "NaN") || t == "?";
}

int find_column(const CsvTable& table, const std::vector<std::string>& names) {
  for (const auto& n : names) {
    const int c = table.column(n);
    if (c >= 0) return c;
  }
  return -1;
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\t\n\r") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

const std::vector<std::string>& id_column_names() {
  static const std::vector<std::string> names = {"id",   "specimen", "specimen_id", "shape_name",
                                                 "name", "file",     "image",       "shape_id"};
  return names;
}

}  // namespace fdaqc::io
