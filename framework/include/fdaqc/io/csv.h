#pragma once
// A small delimited-text reader shared by the outline, landmark and manifest readers. It keeps
// the 1-based line number of every row so that every error can name file and line.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "fdaqc/core/record_io.h"

namespace fdaqc::io {

/// One data row of a delimited file.
struct CsvRow {
  int line = 0;                     ///< 1-based line number in the file
  std::vector<std::string> fields;  ///< unquoted, trimmed
};

/// Whether the first row is a header.
enum class CsvHeader {
  kAuto,  ///< header iff some column is non-numeric in row 1 but numeric in row 2 (see below)
  kYes,
  kNo,
};

/// A parsed delimited file.
struct CsvTable {
  std::string file;                 ///< name used in messages (the path as given)
  char delimiter = ',';             ///< ',', '\t', ';' or ' ' (runs of blanks)
  std::vector<std::string> header;  ///< empty if the file has no header
  int header_line = 0;              ///< 1-based, 0 if no header
  std::vector<CsvRow> rows;         ///< data rows, blank and '#' comment lines skipped

  bool has_header() const { return !header.empty(); }
  /// Index of the header column named `name` (case-insensitive), -1 if absent or no header.
  int column(std::string_view name) const;
  /// "file:line" of a row, for messages.
  std::string where(const CsvRow& row) const;
};

/// Parses delimited text. The delimiter is detected from the first data line: ';' if it has one
/// and every comma in it sits between two digits (the European spreadsheet dialect, with a
/// decimal comma), else ',' if it has one, else tab, else ';', else runs of blanks. In files not
/// separated by commas, a field that is a number with a decimal comma ("1,5") is read as that
/// number ("1.5"). Fields may be double-quoted ("" escapes a quote). A UTF-8 BOM and CR line
/// ends are accepted. Lines that are blank or start with '#' are skipped. A first column with
/// an empty header holding 1, 2, 3, ... (the row names R's write.csv writes by default) is
/// dropped.
///
/// Header detection (kAuto): with two or more rows, the first row is a header iff some column
/// holds a non-number in row 1 and a number in row 2 (so `spec1,1.5,2` followed by
/// `spec2,3,4` is data, `id,x,y` followed by `a,1,2` is a header); a single row is a header iff
/// none of its fields is a number.
/// Throws IOError naming `name` and the line for an unterminated quote.
CsvTable parse_csv(std::string_view text, const std::string& name,
                   CsvHeader header = CsvHeader::kAuto);

/// Reads and parses a file (see parse_csv). Throws IOError naming the file if it cannot be
/// read.
CsvTable read_csv(const std::filesystem::path& path, CsvHeader header = CsvHeader::kAuto);

/// Strict number parsing of a whole field (no trailing text, no decimal comma). "nan" and
/// "inf" parse (so callers can report them as non-finite rather than as non-numeric).
bool parse_number(std::string_view field, double& out);

/// True for the spellings of a missing value in data files: "", "NA", "NaN", "?" (any case).
bool is_missing_token(std::string_view field);

/// The first header column whose name (case-insensitive) is in `names`, in the order of
/// `names`; -1 if none. Used to find an id column among common spellings.
int find_column(const CsvTable& table, const std::vector<std::string>& names);

/// A field for writing: quoted (with "" escapes) if it holds a comma, quote, tab or newline.
std::string csv_field(std::string_view text);

/// A CSV table of result records (fdaqc/core/record.h): a header of the first record's field
/// names, then one row per record with record_cells() quoted by csv_field. Every record must
/// have the same fields (the same metrics). "" for no record.
template <class R>
std::string records_csv(const std::vector<R>& records) {
  std::string out;
  if (records.empty()) return out;
  const auto fields = record_fields(records.front());
  for (size_t k = 0; k < fields.size(); ++k) {
    if (k) out += ',';
    out += fields[k].name;
  }
  out += '\n';
  for (const auto& r : records) {
    const auto cells = record_cells(r);
    for (size_t k = 0; k < cells.size(); ++k) {
      if (k) out += ',';
      out += csv_field(cells[k].second);
    }
    out += '\n';
  }
  return out;
}

/// Common spellings of a specimen id column, most specific first:
/// id, specimen, specimen_id, shape_name, name, file, image, shape_id.
const std::vector<std::string>& id_column_names();

}  // namespace fdaqc::io
