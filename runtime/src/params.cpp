// Parameter schemas and their strict validation against YAML.
#include "onestack/runtime/params.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "onestack/runtime/numbers.hpp"
#include "onestack/runtime/pipeline_config.hpp"

namespace onestack::runtime {

const char* to_string(ParamType t) {
  switch (t) {
    case ParamType::kBool: return "bool";
    case ParamType::kInt: return "int";
    case ParamType::kDouble: return "double";
    case ParamType::kString: return "string";
    case ParamType::kDoubleList: return "double[]";
    case ParamType::kStringList: return "string[]";
  }
  return "?";
}

std::string to_string(const ParamValue& v) {
  std::ostringstream os;
  std::visit(
      [&](const auto& x) {
        using X = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<X, bool>) os << (x ? "true" : "false");
        else if constexpr (std::is_same_v<X, std::string>) os << '"' << x << '"';
        else if constexpr (std::is_same_v<X, std::vector<double>> ||
                           std::is_same_v<X, std::vector<std::string>>) {
          os << '[';
          for (std::size_t i = 0; i < x.size(); ++i) os << (i ? ", " : "") << x[i];
          os << ']';
        } else os << x;
      },
      v);
  return os.str();
}

namespace {
// Exact for every int64 and double (x86-64: a 64-bit mantissa).
bool outside(long double v, const std::optional<double>& min, const std::optional<double>& max) {
  return (min && v < static_cast<long double>(*min)) || (max && v > static_cast<long double>(*max));
}
}  // namespace

ParamSchema& ParamSchema::add(ParamSpec spec) {
  if (find(spec.name)) throw ConfigError({}, "parameter '" + spec.name + "' declared twice");
  if (spec.min && spec.max && *spec.min > *spec.max)
    throw ConfigError({}, "parameter '" + spec.name + "': its range is empty (min > max)");
  bool bad_default = false;
  if (const auto* i = std::get_if<std::int64_t>(&spec.default_value)) bad_default = outside(*i, spec.min, spec.max);
  if (const auto* d = std::get_if<double>(&spec.default_value)) bad_default = outside(*d, spec.min, spec.max);
  if (const auto* l = std::get_if<std::vector<double>>(&spec.default_value))
    for (double d : *l) bad_default = bad_default || outside(d, spec.min, spec.max);
  if (const auto* str = std::get_if<std::string>(&spec.default_value); str && !spec.choices.empty())
    bad_default = std::find(spec.choices.begin(), spec.choices.end(), *str) == spec.choices.end();
  if (bad_default)
    throw ConfigError({}, "parameter '" + spec.name + "': its default " + to_string(spec.default_value) +
                              " is outside its own range or choices");
  specs_.push_back(std::move(spec));
  return *this;
}
ParamSchema& ParamSchema::add_bool(std::string name, bool def, std::string description) {
  return add({std::move(name), ParamType::kBool, def, {}, {}, "", std::move(description), {}});
}
ParamSchema& ParamSchema::add_int(std::string name, std::int64_t def, std::string unit,
                                  std::string description, std::optional<double> min,
                                  std::optional<double> max) {
  return add({std::move(name), ParamType::kInt, def, min, max, std::move(unit), std::move(description), {}});
}
ParamSchema& ParamSchema::add_double(std::string name, double def, std::string unit,
                                     std::string description, std::optional<double> min,
                                     std::optional<double> max) {
  return add({std::move(name), ParamType::kDouble, def, min, max, std::move(unit), std::move(description), {}});
}
ParamSchema& ParamSchema::add_string(std::string name, std::string def, std::string description,
                                     std::vector<std::string> choices) {
  return add({std::move(name), ParamType::kString, std::move(def), {}, {}, "", std::move(description),
              std::move(choices)});
}
ParamSchema& ParamSchema::add_double_list(std::string name, std::vector<double> def, std::string unit,
                                          std::string description) {
  return add({std::move(name), ParamType::kDoubleList, std::move(def), {}, {}, std::move(unit),
              std::move(description), {}});
}
ParamSchema& ParamSchema::add_string_list(std::string name, std::vector<std::string> def,
                                          std::string description) {
  return add({std::move(name), ParamType::kStringList, std::move(def), {}, {}, "", std::move(description), {}});
}
const ParamSpec* ParamSchema::find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

Params Params::defaults(const ParamSchema& schema) {
  Params p;
  for (const auto& s : schema.specs()) p.values_[s.name] = s.default_value;
  return p;
}

const ParamValue& Params::value(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw ConfigError({}, "no parameter '" + name + "' in the schema");
  return it->second;
}

namespace {

[[noreturn]] void fail(const YAML::Node& n, const std::string& file, const std::string& msg) {
  throw ConfigError(location_of(n, file), msg);
}

double parse_number(const YAML::Node& n, const std::string& file, const ParamSpec& spec) {
  if (!n.IsScalar()) fail(n, file, "parameter '" + spec.name + "' must be a " + to_string(spec.type));
  const std::string& s = n.Scalar();
  const auto v = parse_double(s);
  if (!v) fail(n, file, "parameter '" + spec.name + "': '" + s + "' is not a valid number");
  return *v;
}

// An integer as an integer: every int64 exactly (through a double, 2^53 + 1 was 2^53).
std::int64_t parse_integer(const YAML::Node& n, const std::string& file, const ParamSpec& spec) {
  if (!n.IsScalar()) fail(n, file, "parameter '" + spec.name + "' must be an int");
  const std::string& s = n.Scalar();
  IntError e = IntError::kNone;
  const auto v = parse_int(s, &e);
  if (e == IntError::kOutOfRange)
    fail(n, file, "parameter '" + spec.name + "': '" + s + "' is beyond the 64-bit integer range");
  if (!v) fail(n, file, "parameter '" + spec.name + "': '" + s + "' is not a valid integer");
  return *v;
}

void check_range(const YAML::Node& n, const std::string& file, const ParamSpec& spec, long double v) {
  auto fmt = [](long double x) {  // integers exactly, other numbers as before
    std::ostringstream os;
    if (x == std::floor(x) && std::fabs(x) < 9.2e18L) os << static_cast<long long>(x);
    else os << static_cast<double>(x);
    return os.str();
  };
  if (outside(v, spec.min, spec.max)) {
    std::string range = "[" + (spec.min ? fmt(*spec.min) : std::string("-inf")) + ", " +
                        (spec.max ? fmt(*spec.max) : std::string("inf")) + "]";
    fail(n, file, "parameter '" + spec.name + "' = " + fmt(v) + (spec.unit.empty() ? "" : " " + spec.unit) +
                      " is out of range " + range);
  }
}

ParamValue parse_value(const YAML::Node& n, const std::string& file, const ParamSpec& spec) {
  switch (spec.type) {
    case ParamType::kBool: {
      if (n.IsScalar()) {
        const std::string& s = n.Scalar();
        if (s == "true" || s == "True" || s == "yes") return true;
        if (s == "false" || s == "False" || s == "no") return false;
      }
      fail(n, file, "parameter '" + spec.name + "' must be true or false");
    }
    case ParamType::kInt: {
      const std::int64_t v = parse_integer(n, file, spec);
      check_range(n, file, spec, v);
      return v;
    }
    case ParamType::kDouble: {
      double v = parse_number(n, file, spec);
      check_range(n, file, spec, v);
      return v;
    }
    case ParamType::kString: {
      if (!n.IsScalar()) fail(n, file, "parameter '" + spec.name + "' must be a string");
      std::string s = n.Scalar();
      if (!spec.choices.empty()) {
        bool ok = false;
        std::string list;
        for (const auto& c : spec.choices) {
          ok = ok || c == s;
          list += (list.empty() ? "" : ", ") + c;
        }
        if (!ok) fail(n, file, "parameter '" + spec.name + "': '" + s + "' is not one of " + list);
      }
      return s;
    }
    case ParamType::kDoubleList: {
      if (!n.IsSequence()) fail(n, file, "parameter '" + spec.name + "' must be a list of numbers");
      std::vector<double> out;
      for (const auto& e : n) {
        double v = parse_number(e, file, spec);
        check_range(e, file, spec, v);
        out.push_back(v);
      }
      return out;
    }
    case ParamType::kStringList: {
      if (!n.IsSequence()) fail(n, file, "parameter '" + spec.name + "' must be a list of strings");
      std::vector<std::string> out;
      for (const auto& e : n) {
        if (!e.IsScalar()) fail(e, file, "parameter '" + spec.name + "' must be a list of strings");
        out.push_back(e.Scalar());
      }
      return out;
    }
  }
  fail(n, file, "unsupported parameter type");
}

}  // namespace

Params Params::from_yaml(const ParamSchema& schema, const YAML::Node& node, const std::string& file) {
  Params p = defaults(schema);
  if (!node || node.IsNull()) return p;
  if (!node.IsMap()) fail(node, file, "'params' must be a map of parameter names to values");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const ParamSpec* spec = schema.find(key);
    if (!spec) {
      std::string known;
      for (const auto& s : schema.specs()) known += (known.empty() ? "" : ", ") + s.name;
      fail(kv.first, file, "unknown parameter '" + key + "'" +
                               (known.empty() ? " (this component has no parameters)"
                                              : " (known: " + known + ")"));
    }
    p.values_[key] = parse_value(kv.second, file, *spec);
  }
  return p;
}

}  // namespace onestack::runtime
