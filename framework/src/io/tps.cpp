#include "fdaqc/io/tps.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "fdaqc/core/atomic_file.h"
#include "fdaqc/core/errors.h"
#include "fdaqc/core/options.h"
#include "io_util.h"

namespace fdaqc::io {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// `KEY=value` with KEY = letters/digits starting with a letter. Only the text before the first
/// '=' is the keyword, so `IMAGE=LM=3.jpg` is IMAGE with value `LM=3.jpg`.
bool split_keyword(std::string_view line, std::string& key, std::string& value) {
  const size_t eq = line.find('=');
  if (eq == std::string_view::npos) return false;
  const std::string_view k = detail::trim(line.substr(0, eq));
  if (k.empty() || !std::isalpha(static_cast<unsigned char>(k.front()))) return false;
  for (char c : k)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
  key = detail::lower(k);
  for (char& c : key) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  value = std::string(detail::trim(line.substr(eq + 1)));
  return true;
}

enum class Block { kNone, kLandmarks, kCurve, kOutline, kRadii };

struct Parser {
  Parser(const std::string& n, const TpsReadOptions& o) : name(n), options(o) {}

  const std::string& name;
  const TpsReadOptions& options;
  std::vector<TpsRecord> records;

  // State of the record being read.
  bool in_record = false;
  Block block = Block::kNone;
  int remaining = 0;           // data lines still expected for `block`
  int block_line = 0;          // line of the keyword that opened `block`
  int announced = 0;           // count given by that keyword
  Block group = Block::kNone;  // kCurve/kOutline while POINTS= blocks are expected
  int groups_remaining = 0;
  int group_line = 0;
  int group_announced = 0;
  std::vector<Vec2> points;  // coordinates of the open block
  std::vector<double> zs;
  std::vector<std::string> fields_seen;
  int line = 0;

  [[noreturn]] void fail(const std::string& message) const {
    std::ostringstream s;
    s << name << ":" << line << ": ";
    if (in_record) s << "record index " << records.back().index << ": ";
    s << message;
    throw InputError(s.str());
  }

  int count(const std::string& key, const std::string& value) const {
    int n = 0;
    if (!detail::parse_int(value, n) || n < 0)
      fail(key + "=" + value + ": expected a non-negative integer count");
    return n;
  }

  static const char* block_name(Block b) {
    switch (b) {
      case Block::kLandmarks:
        return "LM=";
      case Block::kCurve:
        return "POINTS= (curve)";
      case Block::kOutline:
        return "POINTS= (outline)";
      case Block::kRadii:
        return "RADII=";
      default:
        return "";
    }
  }

  void require_block_done(const std::string& before) const {
    if (remaining > 0) {
      std::ostringstream s;
      s << block_name(block) << announced << " at line " << block_line << " announced " << announced
        << " lines but found " << (announced - remaining) << " before " << before;
      fail(s.str());
    }
  }

  void require_groups_done(const std::string& before) const {
    if (groups_remaining > 0) {
      std::ostringstream s;
      s << (group == Block::kCurve ? "CURVES=" : "OUTLINES=") << group_announced << " at line "
        << group_line << " announced " << group_announced << " POINTS= blocks but found "
        << (group_announced - groups_remaining) << " before " << before;
      fail(s.str());
    }
  }

  void open_block(Block b, int n) {
    block = b;
    remaining = n;
    announced = n;
    block_line = line;
    points.clear();
    zs.clear();
    if (n == 0) close_block();
  }

  void close_block() {
    TpsRecord& r = records.back();
    Points2 p(static_cast<Eigen::Index>(points.size()), 2);
    for (size_t i = 0; i < points.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = points[i];
    switch (block) {
      case Block::kLandmarks:
        r.landmarks.points = std::move(p);
        if (r.dimension == 3)
          r.z = Eigen::Map<Eigen::VectorXd>(zs.data(), static_cast<Eigen::Index>(zs.size()));
        break;
      case Block::kCurve:
        r.curves.push_back(std::move(p));
        break;
      case Block::kOutline:
        r.outlines.push_back(std::move(p));
        break;
      default:
        break;
    }
    block = Block::kNone;
  }

  void data_line(std::string_view t) {
    if (remaining == 0) {
      if (!in_record) fail("expected LM= to start a record, found " + detail::quoted(t));
      if (groups_remaining > 0)
        fail("expected POINTS= (block " + std::to_string(group_announced - groups_remaining + 1) +
             " of " + (group == Block::kCurve ? std::string("CURVES=") : std::string("OUTLINES=")) +
             std::to_string(group_announced) + "), found " + detail::quoted(t));
      fail("unexpected line " + detail::quoted(t) +
           " (not a keyword, and no coordinate lines are expected here)");
    }
    const auto pieces = detail::split_whitespace(t, /*commas=*/false);
    std::vector<double> values;
    for (auto piece : pieces) {
      double v = 0.0;
      if (!detail::parse_double(piece, v))
        fail("value " + detail::quoted(piece) + " is not a number");
      if (!std::isfinite(v)) fail("non-finite value " + detail::quoted(piece));
      values.push_back(v);
    }
    if (block == Block::kRadii) {
      if (values.empty()) fail("empty RADII= line");
      records.back().radii.push_back(values);
    } else {
      const size_t want =
          block == Block::kLandmarks ? static_cast<size_t>(records.back().dimension) : 2;
      if (values.size() != want)
        fail("expected " + std::to_string(want) + " coordinates, found " +
             std::to_string(values.size()) + " in " + detail::quoted(t));
      points.emplace_back(values[0], values[1]);
      if (want == 3) zs.push_back(values[2]);
    }
    if (--remaining == 0) close_block();
  }

  void finish_record() {
    if (!in_record) return;
    TpsRecord& r = records.back();
    // Missing landmarks are decided on the raw (pixel) values, before scaling.
    const Eigen::Index n = r.landmarks.points.rows();
    r.landmarks.missing.assign(static_cast<size_t>(n), false);
    for (Eigen::Index k = 0; k < n; ++k) {
      const double x = r.landmarks.points(k, 0), y = r.landmarks.points(k, 1);
      bool missing = false;
      if (options.missing == "negative")
        missing = x < 0 || y < 0;
      else if (options.missing == "minus_one")
        missing = x == -1.0 && y == -1.0;
      if (missing) {
        r.landmarks.missing[static_cast<size_t>(k)] = true;
        r.landmarks.points.row(k).setConstant(kNaN);
        if (r.z.size() == n) r.z(k) = kNaN;
      }
    }
    if (options.apply_scale && r.scale) {
      const double s = *r.scale;
      r.landmarks.points *= s;
      if (r.z.size()) r.z *= s;
      for (auto& c : r.curves) c *= s;
      for (auto& o : r.outlines) o *= s;
      r.scale_applied = true;
    }
    in_record = false;
  }

  void keyword(const std::string& key, const std::string& value) {
    require_block_done(key + "=");
    if (key == "LM" || key == "LM3") {
      require_groups_done(key + "=");
      finish_record();
      TpsRecord r;
      r.index = static_cast<int>(records.size());
      r.line = line;
      r.dimension = key == "LM3" ? 3 : 2;
      records.push_back(std::move(r));
      in_record = true;
      fields_seen.clear();
      open_block(Block::kLandmarks, count(key, value));
      return;
    }
    if (!in_record) fail(key + "= before the first LM= record");
    TpsRecord& r = records.back();
    if (key == "POINTS") {
      if (groups_remaining == 0) fail("POINTS= outside a CURVES= or OUTLINES= block");
      --groups_remaining;
      open_block(group, count(key, value));
      return;
    }
    require_groups_done(key + "=");
    if (key == "CURVES" || key == "OUTLINES") {
      group = key == "CURVES" ? Block::kCurve : Block::kOutline;
      groups_remaining = group_announced = count(key, value);
      group_line = line;
      return;
    }
    if (key == "RADII") {
      open_block(Block::kRadii, count(key, value));
      return;
    }
    for (const auto& seen : fields_seen)
      if (seen == key) fail(key + "= given twice in one record");
    fields_seen.push_back(key);
    if (key == "IMAGE")
      r.image = value;
    else if (key == "ID")
      r.id = value;
    else if (key == "COMMENT")
      r.comment = value;
    else if (key == "VARIABLES")
      r.variables = value;
    else if (key == "SCALE") {
      // An empty SCALE= (tpsDig writes it when no scale was set) means "no scale".
      if (!value.empty()) {
        double s = 0.0;
        if (!detail::parse_double(value, s) || !std::isfinite(s) || !(s > 0.0))
          fail("SCALE=" + value + ": expected a positive number (units per pixel)");
        r.scale = s;
      }
    } else {
      r.other_fields.emplace_back(key, value);
    }
  }

  void run(std::istream& in) {
    std::string raw;
    while (std::getline(in, raw)) {
      ++line;
      std::string_view t = detail::trim(raw);
      if (line == 1 && t.size() >= 3 && static_cast<unsigned char>(t[0]) == 0xEF &&
          static_cast<unsigned char>(t[1]) == 0xBB && static_cast<unsigned char>(t[2]) == 0xBF)
        t = detail::trim(t.substr(3));
      if (t.empty()) continue;
      std::string key, value;
      if (split_keyword(t, key, value))
        keyword(key, value);
      else
        data_line(t);
    }
    if (in.bad()) throw IOError(name + ": read error");
    ++line;  // errors at end of file point just past the last line
    require_block_done("the end of the file");
    require_groups_done("the end of the file");
    finish_record();
  }
};

std::string number(double v) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, ptr);
}

}  // namespace

std::vector<TpsRecord> parse_tps(std::istream& in, const std::string& name,
                                 const TpsReadOptions& options) {
  config::validate_options(options);
  Parser parser(name, options);
  parser.run(in);
  return std::move(parser.records);
}

std::vector<TpsRecord> read_tps(const std::filesystem::path& path, const TpsReadOptions& options) {
  const std::string text = detail::read_text_file(path);
  std::istringstream in(text);
  return parse_tps(in, path.string(), options);
}

const TpsRecord& find_tps_record(const std::vector<TpsRecord>& records, const std::string& selector,
                                 const std::string& file) {
  for (const auto& r : records)
    if (!r.id.empty() && r.id == selector) return r;
  int index = -1;
  if (detail::parse_int(selector, index)) {
    if (index >= 0 && index < static_cast<int>(records.size()))
      return records[static_cast<size_t>(index)];
    throw InputError(file + ": no record with ID=" + selector + " and record index " + selector +
                     " is out of range (the file has " + std::to_string(records.size()) +
                     " records, indices 0.." + std::to_string(records.size() - 1) + ")");
  }
  throw InputError(file + ": no record with ID=" + selector);
}

std::string format_tps(const std::vector<TpsRecord>& records) {
  std::ostringstream s;
  for (const auto& r : records) {
    // Undo the scaling applied on reading, so SCALE= and the pixel coordinates stay paired.
    auto raw = [&](double v) { return r.scale_applied && r.scale ? v / *r.scale : v; };
    const Eigen::Index n = r.landmarks.points.rows();
    if (r.dimension == 3 && r.z.size() != n)
      throw InputError("TPS record index " + std::to_string(r.index) +
                       ": LM3 record with z of the wrong length");
    s << (r.dimension == 3 ? "LM3=" : "LM=") << n << '\n';
    for (Eigen::Index k = 0; k < n; ++k) {
      const bool missing = (static_cast<size_t>(k) < r.landmarks.missing.size() &&
                            r.landmarks.missing[static_cast<size_t>(k)]) ||
                           !r.landmarks.points.row(k).allFinite();
      if (missing) {
        s << "-1 -1" << (r.dimension == 3 ? " -1" : "") << '\n';
        continue;
      }
      s << number(raw(r.landmarks.points(k, 0))) << ' ' << number(raw(r.landmarks.points(k, 1)));
      if (r.dimension == 3) s << ' ' << number(raw(r.z(k)));
      s << '\n';
    }
    auto blocks = [&](const char* key, const std::vector<Points2>& list) {
      if (list.empty()) return;
      s << key << '=' << list.size() << '\n';
      for (const auto& p : list) {
        s << "POINTS=" << p.rows() << '\n';
        for (Eigen::Index i = 0; i < p.rows(); ++i)
          s << number(raw(p(i, 0))) << ' ' << number(raw(p(i, 1))) << '\n';
      }
    };
    blocks("CURVES", r.curves);
    blocks("OUTLINES", r.outlines);
    if (!r.radii.empty()) {
      s << "RADII=" << r.radii.size() << '\n';
      for (const auto& line : r.radii) {
        for (size_t i = 0; i < line.size(); ++i) s << (i ? " " : "") << number(line[i]);
        s << '\n';
      }
    }
    if (!r.image.empty()) s << "IMAGE=" << r.image << '\n';
    if (!r.id.empty()) s << "ID=" << r.id << '\n';
    if (r.scale) s << "SCALE=" << number(*r.scale) << '\n';
    if (!r.comment.empty()) s << "COMMENT=" << r.comment << '\n';
    if (!r.variables.empty()) s << "VARIABLES=" << r.variables << '\n';
    for (const auto& [k, v] : r.other_fields) s << k << '=' << v << '\n';
  }
  return s.str();
}

void write_tps(const std::filesystem::path& path, const std::vector<TpsRecord>& records) {
  write_file_atomic(path, format_tps(records));
}

}  // namespace fdaqc::io
