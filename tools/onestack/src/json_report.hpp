#pragma once
// JSON forms of the runtime's objects, for --json output.
#include <nlohmann/json.hpp>

#include "onestack/runtime/pipeline.hpp"
#include "onestack/runtime/plugin_loader.hpp"
#include "onestack/runtime/scheduler.hpp"

namespace onestack::cli {

nlohmann::json to_json(const runtime::ParamValue& v);
nlohmann::json to_json(const runtime::ParamSpec& s);
nlohmann::json to_json(const runtime::PluginInfo& p);
nlohmann::json to_json(const runtime::DiagnosticSummary& d);
nlohmann::json pipeline_json(const runtime::Pipeline& p);
nlohmann::json error_json(const std::exception& e);

}  // namespace onestack::cli
