#pragma once
// Load- and configuration-time errors. Every error names the place: a file with
// line:column, a plugin file, or a component.
#include <stdexcept>
#include <string>

namespace onestack::runtime {

struct SourceLocation {
  std::string file;
  int line = 0;    // 1-based, 0 = unknown
  int column = 0;  // 1-based, 0 = unknown
  std::string str() const;
};

class ConfigError : public std::runtime_error {
 public:
  ConfigError(SourceLocation where, const std::string& what);
  const SourceLocation& where() const { return where_; }
  const std::string& reason() const { return reason_; }

 private:
  SourceLocation where_;
  std::string reason_;
};

class PluginError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class WiringError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace onestack::runtime
