#pragma once
// One field list per options struct, used for reading YAML, writing the resolved config and
// printing help (Drake's yaml archive, Ceres' Options). An options struct declares
//
//   struct MyOptions {
//     int neighbourhood = 7;  // comment
//     std::string mode = "auto";
//     template <class V> void visit(V& v) {
//       v.field("neighbourhood", neighbourhood, "DP step-set size M", Range{1, 20});
//       v.choice("mode", mode, "factorisation mode", {"auto", "simplicial", "supernodal"});
//     }
//     void validate() const {}  // optional: cross-field checks, throw ConfigError
//   };
//
// Supported field types: bool, int, double, std::string, std::vector<double>,
// std::vector<std::string>, and nested structs that have visit().
//
// Range and the check of options built in code (validate_options) are in core/options.h, so
// that modules below config (io) can declare options without depending on YAML.
#include <optional>
#include <string>
#include <vector>

#include "fdaqc/core/options.h"

namespace fdaqc::config {

/// Help text of one field, produced from the same visit() that reads YAML.
struct FieldDoc {
  std::string name;  ///< dotted for nested fields
  std::string type;  ///< "int", "double", "bool", "string", "list<double>", ...
  std::string doc;
  std::string default_value;  ///< as YAML would spell it
  std::string allowed;        ///< range or choices, empty if unconstrained
};

}  // namespace fdaqc::config
