#pragma once
// Writers and readers of result records (fdaqc/core/record.h): JSON objects (journal lines,
// summary.json, `--json`), CSV rows (pairs.csv) and text cells (ablation columns). Each follows
// the record's one field list, so a field or a metric added to a record appears in all of them.
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fdaqc/core/errors.h"
#include "fdaqc/core/record.h"

namespace fdaqc {

/// A double as the shortest text that reads back to the same value ("" for NaN / ±inf).
std::string record_number(double value);

namespace detail {

class JsonRecordWriter {
 public:
  explicit JsonRecordWriter(nlohmann::json& out) : out_(out) {}
  template <class T>
  void field(const char* name, const T& value, const char*) {
    out_[name] = value;
  }
  void field(const char* name, const double& value, const char*) { out_[name] = number(value); }
  void metrics(const MetricValues& values) {
    for (const auto& m : values) out_[m.name] = number(m.value);
  }

 private:
  static nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }
  nlohmann::json& out_;
};

class JsonRecordReader {
 public:
  JsonRecordReader(const nlohmann::json& in, const std::vector<std::string>& metric_names)
      : in_(in), metric_names_(metric_names) {}
  template <class T>
  void field(const char* name, T& value, const char*) {
    value = at(name).template get<T>();
  }
  void field(const char* name, double& value, const char*) { value = number(at(name)); }
  void metrics(MetricValues& values) {
    values.clear();
    for (const auto& n : metric_names_) values.push_back({n, number(at(n))});
  }

 private:
  const nlohmann::json& at(const std::string& name) const {
    if (!in_.contains(name)) throw std::out_of_range("no key '" + name + "'");
    return in_.at(name);
  }
  static double number(const nlohmann::json& j) {
    return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
  }
  const nlohmann::json& in_;
  const std::vector<std::string>& metric_names_;
};

class TextRecordWriter {
 public:
  explicit TextRecordWriter(std::vector<std::pair<std::string, std::string>>& out) : out_(out) {}
  void field(const char* name, const int& v, const char*) {
    out_.push_back({name, std::to_string(v)});
  }
  void field(const char* name, const long& v, const char*) {
    out_.push_back({name, std::to_string(v)});
  }
  void field(const char* name, const double& v, const char*) {
    out_.push_back({name, record_number(v)});
  }
  void field(const char* name, const bool& v, const char*) {
    out_.push_back({name, v ? "true" : "false"});
  }
  void field(const char* name, const std::string& v, const char*) { out_.push_back({name, v}); }
  void metrics(const MetricValues& values) {
    for (const auto& m : values) out_.push_back({m.name, record_number(m.value)});
  }

 private:
  std::vector<std::pair<std::string, std::string>>& out_;
};

}  // namespace detail

/// The record as one JSON object: every field under its name, metrics as top-level keys, a
/// missing (NaN) number as null.
template <class R>
nlohmann::json record_to_json(const R& record) {
  nlohmann::json j = nlohmann::json::object();
  detail::JsonRecordWriter w(j);
  record.visit(w);
  return j;
}

/// Reads a record written by record_to_json; its metrics are read under `metric_names`, in that
/// order. Throws std::out_of_range naming the first absent key, nlohmann::json::exception on a
/// value of the wrong type (callers add the file and line).
template <class R>
R record_from_json(const nlohmann::json& j, const std::vector<std::string>& metric_names) {
  R record;
  detail::JsonRecordReader r(j, metric_names);
  record.visit(r);
  return record;
}

/// The record as (name, text) cells in declaration order: numbers in shortest round-trip form
/// (missing = ""), booleans as true/false. What pairs.csv rows and ablation columns hold.
template <class R>
std::vector<std::pair<std::string, std::string>> record_cells(const R& record) {
  std::vector<std::pair<std::string, std::string>> cells;
  detail::TextRecordWriter w(cells);
  record.visit(w);
  return cells;
}

/// The text of one named cell of `record`; throws InputError listing the valid names if the
/// record has no field or metric of that name.
template <class R>
std::string record_cell(const R& record, const std::string& name) {
  std::string valid;
  for (const auto& [n, text] : record_cells(record)) {
    if (n == name) return text;
    valid += (valid.empty() ? "" : ", ") + n;
  }
  throw InputError("no field or metric '" + name + "'; valid names: " + valid);
}

}  // namespace fdaqc
