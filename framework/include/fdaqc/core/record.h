#pragma once
// Result records: per-pair and per-map outcomes whose fields are declared once (docs/extending.md,
// "Results"). A record type lists its fields in one `fields(self, v)` function, in the style of
// the options' visit() lists, and every writer and reader — the journal, pairs.csv,
// summary.json, `--json`, the ablation columns — follows that list. Metric values are not struct
// fields but named entries (MetricValues), so a new metric plugin shows up in every output
// without an edit.
//
// A record type R provides
//   template <class V> void visit(V& v);        // reading: v sees mutable members
//   template <class V> void visit(V& v) const;  // writing
// and both call one static `fields(Self& self, V& v)` that calls, in output order,
//   v.field("name", self.member, "one-line description");  // int, long, double, bool, string
//   v.metrics(self.metrics);                                // the record's MetricValues
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace fdaqc {

/// One named metric value of a pair or a map. NaN = missing (the metric could not be evaluated,
/// e.g. a Teichmüller distance of a map with a flipped face; docs/analysis.md).
struct MetricValue {
  std::string name;
  double value = std::numeric_limits<double>::quiet_NaN();
};

/// The metric values of one record, in the pipeline's metric order (d_fda, d_qc, then the
/// configured metric plugins).
using MetricValues = std::vector<MetricValue>;

/// The value of metric `name`, or NaN if the record has no such entry or it is missing.
inline double metric_value(const MetricValues& values, const std::string& name) {
  for (const auto& m : values)
    if (m.name == name) return m.value;
  return std::numeric_limits<double>::quiet_NaN();
}

/// True if `values` has an entry called `name` (missing or not).
inline bool has_metric(const MetricValues& values, const std::string& name) {
  for (const auto& m : values)
    if (m.name == name) return true;
  return false;
}

/// The kind of a declared record field, as a visitor sees it.
enum class FieldKind { kInteger, kNumber, kBool, kText, kMetric };

/// A field of a record: its name, kind and description (metrics are listed one by one).
struct FieldInfo {
  std::string name;
  FieldKind kind = FieldKind::kNumber;
  std::string description;
};

/// Visitor that lists the fields of a record (metrics expanded with the record's metric names).
class FieldLister {
 public:
  void field(const char* name, const int&, const char* doc) { add(name, FieldKind::kInteger, doc); }
  void field(const char* name, const long&, const char* doc) {
    add(name, FieldKind::kInteger, doc);
  }
  void field(const char* name, const double&, const char* doc) {
    add(name, FieldKind::kNumber, doc);
  }
  void field(const char* name, const bool&, const char* doc) { add(name, FieldKind::kBool, doc); }
  void field(const char* name, const std::string&, const char* doc) {
    add(name, FieldKind::kText, doc);
  }
  void metrics(const MetricValues& values) {
    for (const auto& m : values) add(m.name, FieldKind::kMetric, "metric plugin value");
  }
  const std::vector<FieldInfo>& fields() const { return fields_; }

 private:
  void add(std::string name, FieldKind kind, std::string doc) {
    fields_.push_back({std::move(name), kind, std::move(doc)});
  }
  std::vector<FieldInfo> fields_;
};

/// Every field of `record`, in declaration order (metrics expanded).
template <class R>
std::vector<FieldInfo> record_fields(const R& record) {
  FieldLister lister;
  record.visit(lister);
  return lister.fields();
}

}  // namespace fdaqc
