// Plugin discovery and the ABI check.
#include "onestack/runtime/plugin_loader.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "onestack/runtime/error.hpp"
#include "onestack/runtime/version.hpp"

#ifndef ONESTACK_PLUGIN_RELDIR
#define ONESTACK_PLUGIN_RELDIR "lib/onestack/plugins"
#endif

namespace onestack::runtime {

namespace fs = std::filesystem;

struct PluginRegistry::Handle {
  void* dl = nullptr;
  ~Handle() {
    // Plugins stay mapped until the registry dies; objects they created must be gone by then.
    if (dl) dlclose(dl);
  }
};

PluginRegistry::PluginRegistry() = default;
PluginRegistry::~PluginRegistry() = default;

namespace {
std::string major_minor(const std::string& v) {
  auto first = v.find('.');
  if (first == std::string::npos) return v;
  auto second = v.find('.', first + 1);
  return v.substr(0, second);
}
}  // namespace

std::string check_descriptor(const PluginDescriptor& d) {
  std::ostringstream why;
  if (d.abi_version != kPluginAbiVersion) {
    why << "plugin ABI version " << d.abi_version << ", runtime expects " << kPluginAbiVersion;
    return why.str();
  }
  const std::string rv = d.runtime_version ? d.runtime_version : "(none)";
  if (major_minor(rv) != major_minor(ONESTACK_VERSION)) {
    why << "plugin built against onestack " << rv << ", this runtime is " << ONESTACK_VERSION;
    return why.str();
  }
  const std::string comp = d.compiler ? d.compiler : "(none)";
  if (comp != ONESTACK_COMPILER_TAG) {
    why << "plugin compiler " << comp << ", runtime compiler " << ONESTACK_COMPILER_TAG;
    return why.str();
  }
  const std::string abi = d.cxx_abi ? d.cxx_abi : "(none)";
  if (abi != ONESTACK_CXX_ABI_TAG) {
    why << "plugin C++ ABI " << abi << ", runtime C++ ABI " << ONESTACK_CXX_ABI_TAG;
    return why.str();
  }
  if (!d.factories && d.factory_count > 0) return "plugin descriptor has a null factory table";
  for (std::uint32_t i = 0; i < d.factory_count; ++i) {
    const auto& f = d.factories[i];
    if (!f.name || !f.stage || !f.create || !f.schema) return "factory " + std::to_string(i) + " is incomplete";
  }
  return "";
}

std::vector<fs::path> PluginRegistry::default_search_path(const std::vector<fs::path>& extra) {
  std::vector<fs::path> out = extra;
  if (const char* env = std::getenv("ONESTACK_PLUGIN_PATH")) {
    std::stringstream ss(env);
    std::string item;
    while (std::getline(ss, item, ':'))
      if (!item.empty()) out.emplace_back(item);
  }
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back((exe.parent_path() / ".." / ONESTACK_PLUGIN_RELDIR).lexically_normal());
  return out;
}

void PluginRegistry::scan(const std::vector<fs::path>& dirs) {
  for (const auto& d : dirs) {
    if (std::find(searched_.begin(), searched_.end(), d) != searched_.end()) continue;
    searched_.push_back(d);
    std::error_code ec;
    if (fs::is_regular_file(d, ec)) {
      load(d);
      continue;
    }
    if (!fs::is_directory(d, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const std::string n = e.path().filename().string();
      if (n.rfind("onestack_", 0) == 0 && e.path().extension() == ".so") files.push_back(e.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) load(f);
  }
}

const PluginInfo& PluginRegistry::load(const fs::path& file) {
  const fs::path canonical = fs::weakly_canonical(file);
  for (const auto& p : plugins_)
    if (p.file == canonical) return p;
  PluginInfo info;
  info.file = canonical;
  info.name = file.stem().string();
  void* dl = dlopen(canonical.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!dl) {
    const char* e = dlerror();
    info.refusal = std::string("cannot load: ") + (e ? e : "unknown dlopen error");
    plugins_.push_back(std::move(info));
    return plugins_.back();
  }
  auto handle = std::make_unique<Handle>();
  handle->dl = dl;
  using DescriptorFn = const PluginDescriptor* (*)();
  auto fn = reinterpret_cast<DescriptorFn>(dlsym(dl, "onestack_plugin_descriptor"));
  if (!fn) {
    info.refusal = "no onestack_plugin_descriptor symbol (not built with ONESTACK_PLUGIN)";
  } else if (const PluginDescriptor* d = fn(); !d) {
    info.refusal = "onestack_plugin_descriptor returned null";
  } else {
    info.name = d->plugin_name ? d->plugin_name : info.name;
    info.runtime_version = d->runtime_version ? d->runtime_version : "";
    info.compiler = d->compiler ? d->compiler : "";
    info.cxx_abi = d->cxx_abi ? d->cxx_abi : "";
    info.refusal = check_descriptor(*d);
    if (info.refusal.empty()) {
      for (std::uint32_t i = 0; i < d->factory_count; ++i) {
        const ComponentFactory* f = &d->factories[i];
        if (const ComponentFactory* prev = try_find(f->name)) {
          (void)prev;
          info.refusal = std::string("component '") + f->name + "' is already provided by another plugin";
          info.factories.clear();
          break;
        }
        info.factories.push_back(f);
      }
    }
  }
  info.accepted = info.refusal.empty();
  if (info.accepted) {
    handles_.push_back(std::move(handle));
  } else {
    info.factories.clear();
  }
  plugins_.push_back(std::move(info));
  return plugins_.back();
}

void PluginRegistry::add_builtin(const ComponentFactory* factory, const std::string& origin) {
  if (try_find(factory->name)) throw PluginError(std::string("component '") + factory->name + "' registered twice");
  PluginInfo info;
  info.file = origin;
  info.name = origin;
  info.runtime_version = ONESTACK_VERSION;
  info.compiler = ONESTACK_COMPILER_TAG;
  info.cxx_abi = ONESTACK_CXX_ABI_TAG;
  info.accepted = true;
  info.factories.push_back(factory);
  plugins_.push_back(std::move(info));
}

const ComponentFactory* PluginRegistry::try_find(const std::string& component) const {
  for (const auto& p : plugins_)
    for (const auto* f : p.factories)
      if (component == f->name) return f;
  return nullptr;
}

const ComponentFactory& PluginRegistry::find(const std::string& component) const {
  if (const auto* f = try_find(component)) return *f;
  std::ostringstream msg;
  msg << "unknown component '" << component << "'.";
  std::vector<std::string> names;
  for (const auto& p : plugins_)
    for (const auto* f : p.factories) names.push_back(f->name);
  std::sort(names.begin(), names.end());
  msg << " Found: ";
  if (names.empty()) msg << "(none)";
  for (std::size_t i = 0; i < names.size(); ++i) msg << (i ? ", " : "") << names[i];
  msg << ".";
  for (const auto& p : plugins_)
    if (!p.accepted) msg << " Refused " << p.file.string() << ": " << p.refusal << ".";
  msg << " Searched: ";
  if (searched_.empty()) msg << "(nothing)";
  for (std::size_t i = 0; i < searched_.size(); ++i) msg << (i ? ", " : "") << searched_[i].string();
  msg << ". Add directories with plugin_path in the pipeline file, ONESTACK_PLUGIN_PATH, or --plugin-path.";
  throw PluginError(msg.str());
}

}  // namespace onestack::runtime
