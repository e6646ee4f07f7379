#pragma once
// The options vocabulary every module shares (see config/fields.h for the visit() protocol):
// a numeric field's allowed Range, the detection of visit()/validate(), and the check of an
// options struct built in code (ranges, choices, then validate()). It needs no YAML, so a
// module that declares options (io, plugins) does not depend on the config module, which adds
// strict YAML reading and writing on top (config/yaml_fields.h). The names stay in
// fdaqc::config, where the rest of the field machinery lives.
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "fdaqc/core/errors.h"

namespace fdaqc::config {

/// Closed interval [min, max] a numeric field must lie in (open ends by flag).
struct Range {
  double min;
  double max;
  bool min_open = false;
  bool max_open = false;
  bool contains(double x) const;
  std::string describe() const;  ///< e.g. "[1, 20]" or "(0, 1)"
};

/// What an options struct's validate() throws to name the field that breaks a rule: the YAML
/// reader then reports the file:line:column of that field's value (config::read_options), and
/// validate_options() the full key path. `field` is relative to the struct, dotted for a
/// nested field ("inner.tolerance"). A plain ConfigError from validate() is reported at the
/// options map instead.
class FieldError : public ConfigError {
 public:
  FieldError(std::string field, std::string message)
      : ConfigError(field + ": " + message),
        field_(std::move(field)),
        message_(std::move(message)) {}
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }  ///< without the field

 private:
  std::string field_;
  std::string message_;
};

/// `prefix.name`, or `name` for an empty prefix.
std::string join_key(const std::string& prefix, const std::string& name);
/// "a, b, c" ("(none)" for an empty list).
std::string join_choices(const std::vector<std::string>& choices);
/// Shortest decimal text that reads back to exactly `value` (std::to_chars).
std::string shortest_double(double value);

template <class T>
struct HasVisit {
  template <class U>
  static auto test(int) -> decltype(&U::template visit<struct ProbeVisitor>, std::true_type{});
  template <class U>
  static std::false_type test(...);
  static constexpr bool value = decltype(test<T>(0))::value;
};

template <class T>
struct HasValidate {
  template <class U>
  static auto test(int) -> decltype(std::declval<const U&>().validate(), std::true_type{});
  template <class U>
  static std::false_type test(...);
  static constexpr bool value = decltype(test<T>(0))::value;
};

/// Checks every ranged field and choice of an already-built options struct (for options set
/// in code rather than read from YAML), then calls its validate() if it has one.
class RangeChecker {
 public:
  explicit RangeChecker(std::string prefix) : prefix_(std::move(prefix)) {}
  template <class T>
  void field(const char* name, T& value, const char*) {
    if constexpr (HasVisit<T>::value) {
      RangeChecker sub(join_key(prefix_, name));
      value.visit(sub);
      if constexpr (HasValidate<T>::value) sub.validate(value);
    }
  }
  template <class T>
  void field(const char* name, T& value, const char*, const Range& range) {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      if (!range.contains(static_cast<double>(value))) {
        std::ostringstream s;
        s << join_key(prefix_, name) << ": value " << value << " is outside the allowed range "
          << range.describe();
        throw ConfigError(s.str());
      }
    }
  }
  void choice(const char* name, std::string& value, const char*,
              const std::vector<std::string>& choices);

  /// Calls options.validate(); a FieldError gets this checker's prefix on its field.
  template <class Options>
  void validate(const Options& options) const {
    try {
      options.validate();
    } catch (const FieldError& e) {
      if (prefix_.empty()) throw;
      throw FieldError(join_key(prefix_, e.field()), e.message());
    }
  }

 private:
  std::string prefix_;
};

/// Validates options (ranges, choices, then Options::validate() if present). Throws
/// ConfigError naming `key_path` and the field (a FieldError of validate() gets `key_path`
/// prefixed to its field).
template <class Options>
void validate_options(const Options& options, const std::string& key_path = "") {
  Options copy = options;
  RangeChecker checker(key_path);
  copy.visit(checker);
  if constexpr (HasValidate<Options>::value) checker.validate(copy);
}

}  // namespace fdaqc::config
