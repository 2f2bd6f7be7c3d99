#include "json_report.hpp"

namespace onestack::cli {

using nlohmann::json;

json to_json(const runtime::ParamValue& v) {
  return std::visit([](const auto& x) { return json(x); }, v);
}

json to_json(const runtime::ParamSpec& s) {
  json j{{"name", s.name}, {"type", runtime::to_string(s.type)}, {"default", to_json(s.default_value)},
         {"unit", s.unit}, {"description", s.description}};
  j["min"] = s.min ? json(*s.min) : json(nullptr);
  j["max"] = s.max ? json(*s.max) : json(nullptr);
  if (!s.choices.empty()) j["choices"] = s.choices;
  return j;
}

json to_json(const runtime::PluginInfo& p) {
  json comps = json::array();
  for (const auto* f : p.factories)
    comps.push_back({{"name", f->name}, {"stage", f->stage}, {"description", f->description ? f->description : ""}});
  return {{"file", p.file.string()}, {"name", p.name}, {"accepted", p.accepted}, {"refusal", p.refusal},
          {"runtime_version", p.runtime_version}, {"compiler", p.compiler}, {"cxx_abi", p.cxx_abi},
          {"components", comps}};
}

json to_json(const runtime::DiagnosticSummary& d) {
  json comps = json::array();
  for (const auto& c : d.components) {
    json values = json::object();
    for (const auto& kv : c.values) values[kv.key] = kv.value;
    comps.push_back({{"name", c.name}, {"level", runtime::to_string(c.level)}, {"message", c.message}, {"values", values}});
  }
  json topics = json::array();
  for (const auto& t : d.topics)
    topics.push_back({{"topic", t.topic}, {"writer", t.writer}, {"published", t.published}, {"rate_hz", t.rate_hz},
                      {"delay_ms", t.delay_ms}, {"silent_s", t.silent_s}, {"level", runtime::to_string(t.level)},
                      {"message", t.message}});
  return {{"stamp_s", runtime::to_seconds(d.stamp)}, {"overall", runtime::to_string(d.overall)},
          {"components", comps}, {"topics", topics}};
}

json pipeline_json(const runtime::Pipeline& p) {
  json comps = json::array();
  for (const auto& s : p.slots()) {
    const auto st = s->status().snapshot();
    comps.push_back({{"name", s->name()}, {"component", s->factory_name()}, {"stage", s->stage()},
                     {"trigger", s->trigger().str()}, {"priority", s->priority()}, {"inputs", s->inputs()},
                     {"outputs", s->outputs()}, {"state", runtime::to_string(s->state())}, {"steps", s->steps()},
                     {"faults", s->faults()}, {"restarts", s->restarts()}, {"last_error", s->last_error()},
                     {"level", runtime::to_string(st.level)}, {"message", st.message}});
  }
  json topics = json::array();
  for (const auto* t : p.topics()) {
    json readers = json::array();
    for (const auto* r : t->readers())
      readers.push_back({{"owner", r->owner()},
                         {"kind", r->options().kind == runtime::ReaderKind::kLatest ? "latest" : "queue"},
                         {"depth", r->options().depth}, {"received", r->received()}, {"dropped", r->dropped()}});
    topics.push_back({{"name", t->name()}, {"type", t->type().name}, {"writer", t->writer()},
                      {"latched", t->latched()}, {"published", t->stats().published}, {"readers", readers}});
  }
  return {{"pipeline", p.config().name}, {"file", p.config().file.string()}, {"clock", p.config().clock},
          {"scheduler", p.config().scheduler.mode}, {"components", comps}, {"topics", topics},
          {"warnings", p.report().warnings}};
}

json error_json(const std::exception& e) {
  json j{{"message", e.what()}};
  if (const auto* ce = dynamic_cast<const runtime::ConfigError*>(&e)) {
    j["file"] = ce->where().file;
    j["line"] = ce->where().line;
    j["column"] = ce->where().column;
    j["reason"] = ce->reason();
  }
  return j;
}

}  // namespace onestack::cli
