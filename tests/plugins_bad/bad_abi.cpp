// A plugin whose descriptor does not match the runtime: the loader must refuse it.
#include "onestack/runtime/plugin.hpp"

namespace {
onestack::runtime::Component* create_nothing() { return nullptr; }
onestack::runtime::ParamSchema no_schema() { return {}; }
const onestack::runtime::ComponentFactory kFactories[] = {
    {"bad_component", "generic", "never loaded", &no_schema, &create_nothing}};
}  // namespace

extern "C" __attribute__((visibility("default"))) const onestack::runtime::PluginDescriptor*
onestack_plugin_descriptor() {
  static const onestack::runtime::PluginDescriptor d{
      onestack::runtime::kPluginAbiVersion, ONESTACK_VERSION, "gcc-3", ONESTACK_CXX_ABI_TAG, "bad_abi", kFactories, 1};
  return &d;
}
