#pragma once
// The plugin ABI. Every plugin shared library exports exactly one C symbol,
// `onestack_plugin_descriptor`, returning a descriptor with the ABI version, the runtime
// version it was built against, the compiler and libstdc++ ABI tags, and a table of
// component factories. The loader compares all of them before touching a factory.
//
//   ONESTACK_PLUGIN("my_plugins",
//                   ONESTACK_COMPONENT(MyPlanner, "my_planner", "planner", "what it does"))
#include <cstdint>

#include "onestack/runtime/component.hpp"
#include "onestack/runtime/params.hpp"
#include "onestack/runtime/version.hpp"

namespace onestack::runtime {

// Raised whenever the interface plugins are built against changes (2: StatusReporter reports
// string_view / KeyValueView lists, MissionStage::update fills MissionOutputs; 3: a Reader
// keeps each message's publication time and sequence number, OperatorCommand has the
// recorder's kinds; 4: Trigger has a timeout, GuardInputs the driving area).
inline constexpr std::uint32_t kPluginAbiVersion = 4;

struct ComponentFactory {
  const char* name;         // unique component name used in pipeline YAML
  const char* stage;        // stage kind: localization, perception, ..., or "generic"
  const char* description;
  ParamSchema (*schema)();
  Component* (*create)();
};

struct PluginDescriptor {
  std::uint32_t abi_version;
  const char* runtime_version;  // ONESTACK_VERSION the plugin was built against
  const char* compiler;         // e.g. "gcc-12"
  const char* cxx_abi;          // e.g. "libstdc++-12/cxx11"
  const char* plugin_name;
  const ComponentFactory* factories;
  std::uint32_t factory_count;
};

template <class C>
concept HasSchema = requires { { C::schema() } -> std::same_as<ParamSchema>; };

template <class C>
ParamSchema schema_of() {
  if constexpr (HasSchema<C>) return C::schema();
  else return ParamSchema{};
}

}  // namespace onestack::runtime

#define ONESTACK_STRINGIFY_IMPL(x) #x
#define ONESTACK_STRINGIFY(x) ONESTACK_STRINGIFY_IMPL(x)
#define ONESTACK_COMPILER_TAG "gcc-" ONESTACK_STRINGIFY(__GNUC__)
#define ONESTACK_CXX_ABI_TAG \
  "libstdc++-" ONESTACK_STRINGIFY(_GLIBCXX_RELEASE) "/cxx11abi-" ONESTACK_STRINGIFY(_GLIBCXX_USE_CXX11_ABI)

#define ONESTACK_COMPONENT(Class, name, stage, description)                            \
  ::onestack::runtime::ComponentFactory {                                              \
    name, stage, description, &::onestack::runtime::schema_of<Class>,                  \
        []() -> ::onestack::runtime::Component* { return new Class(); }                \
  }

#define ONESTACK_PLUGIN(plugin_name, ...)                                                    \
  extern "C" __attribute__((visibility("default"))) const ::onestack::runtime::PluginDescriptor* \
  onestack_plugin_descriptor() {                                                             \
    static const ::onestack::runtime::ComponentFactory factories[] = {__VA_ARGS__};          \
    static const ::onestack::runtime::PluginDescriptor descriptor{                           \
        ::onestack::runtime::kPluginAbiVersion, ONESTACK_VERSION, ONESTACK_COMPILER_TAG,     \
        ONESTACK_CXX_ABI_TAG, plugin_name, factories,                                        \
        static_cast<std::uint32_t>(sizeof(factories) / sizeof(factories[0]))};               \
    return &descriptor;                                                                      \
  }
