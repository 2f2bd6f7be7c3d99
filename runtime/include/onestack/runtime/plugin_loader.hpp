#pragma once
// Finds plugin libraries (onestack_*.so) on a search path, checks each descriptor
// against this runtime, and offers the factories of the accepted ones. Refused and
// broken libraries are kept with the reason, so an unknown-component error can list
// what was found, what was refused, and where the loader looked.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "onestack/runtime/plugin.hpp"

namespace onestack::runtime {

struct PluginInfo {
  std::filesystem::path file;
  std::string name;
  std::string runtime_version;
  std::string compiler;
  std::string cxx_abi;
  bool accepted = false;
  std::string refusal;  // why it was not accepted
  std::vector<const ComponentFactory*> factories;
};

// Checks a descriptor against this runtime; returns "" or the reason for refusal,
// naming what the plugin has and what the runtime expects.
std::string check_descriptor(const PluginDescriptor& d);

class PluginRegistry {
 public:
  PluginRegistry();
  ~PluginRegistry();
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;

  // Search path: `extra` first, then $ONESTACK_PLUGIN_PATH, then the install prefix
  // (<exe>/../lib/onestack/plugins).
  static std::vector<std::filesystem::path> default_search_path(
      const std::vector<std::filesystem::path>& extra = {});

  // Scans every directory (non-recursive) for onestack_*.so; a file given directly is
  // loaded as well. Never throws for a bad library: it is recorded as refused.
  void scan(const std::vector<std::filesystem::path>& dirs);
  // Loads one library file (also used by tests). Returns its info.
  const PluginInfo& load(const std::filesystem::path& file);
  // Adds factories compiled into the host (no shared library).
  void add_builtin(const ComponentFactory* factory, const std::string& origin);

  // The factory for a component name; throws PluginError listing what exists.
  const ComponentFactory& find(const std::string& component) const;
  const ComponentFactory* try_find(const std::string& component) const;
  const std::vector<PluginInfo>& plugins() const { return plugins_; }
  const std::vector<std::filesystem::path>& searched() const { return searched_; }

 private:
  struct Handle;
  std::vector<PluginInfo> plugins_;
  std::vector<std::unique_ptr<Handle>> handles_;
  std::vector<std::filesystem::path> searched_;
};

}  // namespace onestack::runtime
