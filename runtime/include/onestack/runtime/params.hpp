#pragma once
// Typed parameter schemas and validated parameter sets. Each component declares its
// parameters (name, type, default, range, unit, description); the YAML is checked
// against the schema before anything starts, and errors carry file:line:column.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "onestack/runtime/error.hpp"

namespace YAML {
class Node;
}

namespace onestack::runtime {

enum class ParamType { kBool, kInt, kDouble, kString, kDoubleList, kStringList };
const char* to_string(ParamType t);

using ParamValue = std::variant<bool, std::int64_t, double, std::string, std::vector<double>,
                                std::vector<std::string>>;
std::string to_string(const ParamValue& v);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kDouble;
  ParamValue default_value;
  std::optional<double> min;  // numeric types: inclusive range; lists: per element
  std::optional<double> max;
  std::string unit;
  std::string description;
  std::vector<std::string> choices;  // strings: allowed values (empty = any)
};

class ParamSchema {
 public:
  ParamSchema& add(ParamSpec spec);
  ParamSchema& add_bool(std::string name, bool def, std::string description);
  ParamSchema& add_int(std::string name, std::int64_t def, std::string unit, std::string description,
                       std::optional<double> min = {}, std::optional<double> max = {});
  ParamSchema& add_double(std::string name, double def, std::string unit, std::string description,
                          std::optional<double> min = {}, std::optional<double> max = {});
  ParamSchema& add_string(std::string name, std::string def, std::string description,
                          std::vector<std::string> choices = {});
  ParamSchema& add_double_list(std::string name, std::vector<double> def, std::string unit,
                               std::string description);
  ParamSchema& add_string_list(std::string name, std::vector<std::string> def, std::string description);
  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* find(const std::string& name) const;

 private:
  std::vector<ParamSpec> specs_;
};

// A validated set: every schema key present (YAML value or default), every value in range.
class Params {
 public:
  Params() = default;
  static Params defaults(const ParamSchema& schema);
  // Validates `node` (a YAML map, may be null/undefined) against `schema`.
  // `file` names the YAML file for error messages.
  static Params from_yaml(const ParamSchema& schema, const YAML::Node& node, const std::string& file);

  template <class T>
  T get(const std::string& name) const {
    const ParamValue& v = value(name);
    if (const T* p = std::get_if<T>(&v)) return *p;
    throw ConfigError({}, "parameter '" + name + "' requested with the wrong type");
  }
  double get_double(const std::string& name) const { return get<double>(name); }
  std::int64_t get_int(const std::string& name) const { return get<std::int64_t>(name); }
  bool get_bool(const std::string& name) const { return get<bool>(name); }
  std::string get_string(const std::string& name) const { return get<std::string>(name); }
  const ParamValue& value(const std::string& name) const;
  bool contains(const std::string& name) const { return values_.count(name) != 0; }
  const std::map<std::string, ParamValue>& values() const { return values_; }
  void set(const std::string& name, ParamValue v) { values_[name] = std::move(v); }

 private:
  std::map<std::string, ParamValue> values_;
};

}  // namespace onestack::runtime
