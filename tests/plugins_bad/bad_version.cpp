// A plugin built against another ABI version of the descriptor: refused.
#include "onestack/runtime/plugin.hpp"

namespace {
onestack::runtime::Component* create_nothing() { return nullptr; }
onestack::runtime::ParamSchema no_schema() { return {}; }
const onestack::runtime::ComponentFactory kFactories[] = {
    {"bad_version_component", "generic", "never loaded", &no_schema, &create_nothing}};
}  // namespace

extern "C" __attribute__((visibility("default"))) const onestack::runtime::PluginDescriptor*
onestack_plugin_descriptor() {
  static const onestack::runtime::PluginDescriptor d{
      onestack::runtime::kPluginAbiVersion + 1, "9.9.0", ONESTACK_COMPILER_TAG, ONESTACK_CXX_ABI_TAG, "bad_version",
      kFactories, 1};
  return &d;
}
