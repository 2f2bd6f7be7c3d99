#include "onestack/topics.hpp"

namespace onestack::topics {

const TopicSpec* find_topic(std::string_view name) {
  for (const auto& s : kTopicTable) {
    if (!s.name.empty() && s.name.back() == '*') {
      const auto prefix = s.name.substr(0, s.name.size() - 1);
      if (name.substr(0, prefix.size()) == prefix && name.size() > prefix.size()) return &s;
    } else if (s.name == name) {
      return &s;
    }
  }
  return nullptr;
}

runtime::Duration silence_timeout(std::string_view name) {
  const TopicSpec* s = find_topic(name);
  if (!s || s->rate_hz <= 0) return runtime::Duration{0};
  return runtime::period_from_hz(s->rate_hz) * 3 + std::chrono::milliseconds(100);
}

runtime::ReaderOptions reader_options(std::string_view name) {
  const TopicSpec* s = find_topic(name);
  if (!s || s->reader == RK::kLatest) return runtime::ReaderOptions::latest();
  return runtime::ReaderOptions::queue(s->depth);
}

void apply_topic_table(runtime::Pipeline& pipeline) {
  for (runtime::TopicBase* t : pipeline.topics()) {
    const TopicSpec* s = find_topic(t->name());
    if (!s) continue;
    if (t->type().name != s->type) {
      const std::string what = "topic '" + t->name() + "' carries " + t->type().name +
                               ", but the topic table fixes it to " + std::string(s->type);
      const runtime::ComponentSlot* writer = t->has_writer() ? pipeline.slot(t->writer()) : nullptr;
      if (writer) throw runtime::ConfigError(writer->where(), what + " (written by '" + writer->name() + "')");
      throw runtime::WiringError(what);
    }
    if (s->rate_hz > 0 && t->has_writer() && t->name() != kDiagnostics) {
      runtime::TopicExpectation e;
      e.min_rate_hz = s->rate_hz / 2;
      e.timeout = silence_timeout(t->name());
      pipeline.expect_topic(t->name(), e);
    }
  }
}

}  // namespace onestack::topics
