// Run-folder fingerprints (pipeline/fingerprint.h, docs/reliability.md).
#include "fdaqc/pipeline/fingerprint.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>

#include "fdaqc/core/errors.h"

#ifndef FDAQC_VERSION
#define FDAQC_VERSION "unknown"
#endif

namespace fdaqc {

namespace {

constexpr const char* kHeaderKey = "fdaqc_journal_header";
constexpr int kHeaderFormat = 1;
constexpr size_t kMaxListed = 6;  // differences listed per kind before "and N more"

// FNV-1a, 64 bit.
class Fnv64 {
 public:
  void bytes(const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t k = 0; k < n; ++k) {
      h_ ^= p[k];
      h_ *= 0x100000001b3ULL;
    }
  }
  void text(const std::string& s) {
    const std::uint64_t n = s.size();
    bytes(&n, sizeof n);  // length first: ("ab","c") and ("a","bc") differ
    bytes(s.data(), s.size());
  }
  void number(double x) {
    if (x == 0.0) x = 0.0;  // -0 and +0 are the same point
    if (std::isnan(x)) x = std::numeric_limits<double>::quiet_NaN();  // one NaN pattern
    std::uint64_t bits = 0;
    std::memcpy(&bits, &x, sizeof bits);
    bytes(&bits, sizeof bits);
  }
  void integer(std::int64_t v) { bytes(&v, sizeof v); }
  std::string hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016" PRIx64, h_);
    return buf;
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

nlohmann::json yaml_to_json(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& kv : node)
        j[kv.first.IsScalar() ? kv.first.Scalar() : kv.first.Tag()] = yaml_to_json(kv.second);
      return j;
    }
    case YAML::NodeType::Sequence: {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& item : node) j.push_back(yaml_to_json(item));
      return j;
    }
    case YAML::NodeType::Scalar:
      return node.Scalar();
    default:
      return nullptr;
  }
}

std::string shown(const nlohmann::json& value) {
  std::string s = value.is_string()
                      ? "'" + value.get<std::string>() + "'"
                      : value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (s.size() > 80) s = s.substr(0, 77) + "...";
  return s;
}

void diff_json(const nlohmann::json& a, const nlohmann::json& b, const std::string& path,
               std::vector<std::string>& out) {
  const std::string where = path.empty() ? "config" : path;
  if (a.is_object() && b.is_object()) {
    // A plugin slot whose type changed: its params belong to another plugin, name the type only.
    if (a.contains("type") && b.contains("type") && a.at("type") != b.at("type")) {
      const std::string sub = path.empty() ? "type" : path + ".type";
      out.push_back(sub + ": " + shown(a.at("type")) + " in the journal, " + shown(b.at("type")) +
                    " now");
      return;
    }
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const auto& k : keys) {
      const std::string sub = path.empty() ? k : path + "." + k;
      if (!a.contains(k))
        out.push_back(sub + ": not in the journal's config, " + shown(b.at(k)) + " now");
      else if (!b.contains(k))
        out.push_back(sub + ": " + shown(a.at(k)) + " in the journal, not set now");
      else
        diff_json(a.at(k), b.at(k), sub, out);
    }
    return;
  }
  if (a.is_array() && b.is_array() && a.size() == b.size()) {
    for (size_t k = 0; k < a.size(); ++k)
      diff_json(a[k], b[k], path + "[" + std::to_string(k) + "]", out);
    return;
  }
  if (a != b) out.push_back(where + ": " + shown(a) + " in the journal, " + shown(b) + " now");
}

void add_limited(std::vector<std::string>& out, const std::vector<std::string>& items) {
  for (size_t k = 0; k < items.size() && k < kMaxListed; ++k) out.push_back(items[k]);
  if (items.size() > kMaxListed)
    out.push_back("and " + std::to_string(items.size() - kMaxListed) + " more");
}

RunFingerprint parse_header(const nlohmann::json& j) {
  RunFingerprint f;
  f.version = j.at("fdaqc_version").get<std::string>();
  f.config = j.at("config");
  for (const auto& s : j.at("specimens"))
    f.specimens.emplace_back(s.at(0).get<std::string>(), s.at(1).get<std::string>());
  return f;
}

}  // namespace

std::string RunFingerprint::digest() const {
  Fnv64 h;
  h.text(version);
  h.text(config.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  h.integer(static_cast<std::int64_t>(specimens.size()));
  for (const auto& [id, hash] : specimens) {
    h.text(id);
    h.text(hash);
  }
  return h.hex();
}

std::string specimen_content_hash(const Specimen& s) {
  Fnv64 h;
  h.text(s.id);
  const Points2& p = s.outline.points;
  h.integer(p.rows());
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    h.number(p(i, 0));
    h.number(p(i, 1));
  }
  h.integer(s.outline_reversed ? 1 : 0);
  const Points2& l = s.landmarks.points;
  h.integer(l.rows());
  for (Eigen::Index i = 0; i < l.rows(); ++i) {
    const bool missing = static_cast<size_t>(i) < s.landmarks.missing.size() &&
                         s.landmarks.missing[static_cast<size_t>(i)];
    h.integer(missing ? 1 : 0);
    h.number(l(i, 0));
    h.number(l(i, 1));
  }
  h.integer(static_cast<std::int64_t>(s.outline_landmark_indices.size()));
  for (int k : s.outline_landmark_indices) h.integer(k);
  h.number(s.scale);
  return h.hex();
}

RunFingerprint make_run_fingerprint(const YAML::Node& resolved,
                                    const std::vector<Specimen>& specimens) {
  RunFingerprint f;
  f.version = FDAQC_VERSION;
  f.config = yaml_to_json(resolved);
  if (f.config.is_object()) {
    // Keys that change how fast pairs are computed or what is done after them, never a pair.
    for (const char* key :
         {"threads", "task", "analysis", "clusterer", "inspect", "map", "morph", "figures"})
      f.config.erase(key);
    // The cache size changes how often a registration is computed again, never its result.
    if (f.config.contains("registration") && f.config["registration"].is_object())
      f.config["registration"].erase("pair_cache_mb");
    // The dataset is compared by content (ids and hashes), not by where its manifest lies.
    if (f.config.contains("dataset") && f.config["dataset"].is_object()) {
      f.config["dataset"].erase("manifest");
      f.config["dataset"].erase("label_column");  // labels are used only after the pairs
    }
  }
  for (const auto& s : specimens) f.specimens.emplace_back(s.id, specimen_content_hash(s));
  return f;
}

std::string journal_header_line(const RunFingerprint& f) {
  nlohmann::json j;
  j[kHeaderKey] = kHeaderFormat;
  j["digest"] = f.digest();
  j["fdaqc_version"] = f.version;
  j["config"] = f.config;
  nlohmann::json specimens = nlohmann::json::array();
  for (const auto& [id, hash] : f.specimens) specimens.push_back({id, hash});
  j["specimens"] = specimens;
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

bool is_journal_header(const std::string& line) {
  if (line.find(kHeaderKey) == std::string::npos) return false;
  try {
    const auto j = nlohmann::json::parse(line);
    return j.is_object() && j.contains(kHeaderKey);
  } catch (const std::exception&) {
    return false;
  }
}

std::vector<std::string> fingerprint_differences(const RunFingerprint& recorded,
                                                 const RunFingerprint& current) {
  std::vector<std::string> out;
  if (recorded.version != current.version)
    out.push_back("fdaqc version: " + recorded.version + " in the journal, " + current.version +
                  " now");
  std::vector<std::string> config;
  diff_json(recorded.config, current.config, "", config);
  add_limited(out, config);

  std::vector<std::string> data;
  const auto& a = recorded.specimens;
  const auto& b = current.specimens;
  if (a.size() != b.size())
    data.push_back("the dataset has " + std::to_string(b.size()) + " specimens, the journal " +
                   std::to_string(a.size()));
  for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    if (a[k].first != b[k].first)
      data.push_back("specimen " + std::to_string(k) + ": '" + a[k].first + "' in the journal, '" +
                     b[k].first + "' now");
    else if (a[k].second != b[k].second)
      data.push_back("specimen '" + a[k].first + "': its outline or landmarks changed");
  }
  add_limited(out, data);
  return out;
}

JournalCheck check_journal(const std::filesystem::path& journal, const RunFingerprint& expected,
                           const std::string& advice) {
  JournalCheck check;
  std::error_code ec;
  if (!std::filesystem::exists(journal, ec)) return check;
  check.exists = true;
  std::ifstream in(journal, std::ios::binary);
  if (!in) throw IOError(journal.string() + ": cannot open the journal for reading");
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  if (in.bad()) throw IOError(journal.string() + ": read error");
  const std::string refuse = "; its pairs cannot be reused for this run (" + advice + ")";
  if (lines.empty() || !is_journal_header(lines.front()))
    throw InputError(journal.string() +
                     ":1: no fingerprint header (written by an older fdaqc, or not a journal)" +
                     refuse);
  RunFingerprint recorded;
  try {
    recorded = parse_header(nlohmann::json::parse(lines.front()));
  } catch (const std::exception& e) {
    throw InputError(journal.string() + ":1: unreadable fingerprint header (" + e.what() + ")" +
                     refuse);
  }
  if (recorded.digest() != expected.digest()) {
    std::vector<std::string> diffs = fingerprint_differences(recorded, expected);
    if (diffs.empty()) diffs.push_back("the fingerprints differ");
    std::string text;
    for (const auto& d : diffs) text += (text.empty() ? "" : "; ") + d;
    throw InputError(journal.string() + ": computed with another setup: " + text + refuse);
  }
  for (size_t k = 1; k < lines.size(); ++k) {
    if (lines[k].empty()) continue;
    bool complete = true;
    if (k + 1 == lines.size()) {
      // A run killed while writing leaves at most one incomplete line, the last one.
      complete = nlohmann::json::accept(lines[k]);
      if (!complete) check.torn_line = static_cast<int>(k + 1);
    }
    if (complete) ++check.records;
  }
  return check;
}

}  // namespace fdaqc
