#include "bag_commands.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <span>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "onestack/dds/encoded_topic.hpp"
#include "onestack/dds/participant.hpp"
#include "onestack/dds/schema.hpp"
#include "onestack/mcap/reader.hpp"
#include "onestack/runtime/clock.hpp"
#include "onestack/runtime/numbers.hpp"
#include "onestack/runtime/pipeline.hpp"
#include "onestack/runtime/scheduler.hpp"
#include "onestack/topics.hpp"
#include "scenario_commands.hpp"

namespace onestack::cli {

namespace fs = std::filesystem;
namespace rt = onestack::runtime;
using nlohmann::json;

namespace {

const char* kBagUsage =
    "usage: onestack bag info FILE.mcap [--json]\n"
    "       onestack bag echo FILE.mcap TOPIC [--limit N]\n"
    "  info: channels (topic, type, messages, rate), duration, chunks; a cut file is read up to its last complete chunk\n"
    "  echo: the messages of one channel (its /ros/name or in-process topic) as JSON lines\n";

const char* kReplayUsage =
    "usage: onestack replay FILE.mcap [--pipeline PIPELINE.yaml] [--scenario FILE --vehicle NAME] [--replace NAME]...\n"
    "                       [--out DIR] [--json] [--plugin-path DIR]\n"
    "  pipeline, scenario and vehicle default to the recording's (scenario run --record writes them)\n"
    "  runs the pipeline on the deterministic scheduler with the replaced components (default: every sim_*\n"
    "  component and the localization stage) standing in by the recording: each one's recorded outputs are\n"
    "  published at their recorded times under its name and trigger. The other components' recorded outputs\n"
    "  are recorded again (DIR/replay.mcap, default DIR: replay/ beside FILE) and compared message by message;\n"
    "  the edge's components (dds_bridge, foxglove_ws, mcap_recorder) are left out\n"
    "  exit 0: every compared topic equal; 1: a difference (the report says where it starts); 2: an error\n";

struct ChannelStats {
  std::string topic, type, onestack_topic, writer;
  std::uint64_t count = 0, bytes = 0, first = 0, last = 0;
};

struct FileStats {
  std::map<std::uint16_t, ChannelStats> channels;
  mcap::ScanResult scan;
  std::uint64_t first = 0, last = 0;
};

FileStats read_stats(mcap::Reader& r) {
  FileStats f;
  bool any = false;
  f.scan = r.scan([&](const mcap::MessageView& m) {
    auto& c = f.channels[m.channel->id];
    if (c.count == 0) {
      c.topic = m.channel->topic;
      const auto s = r.schemas().find(m.channel->schema_id);
      c.type = s == r.schemas().end() ? "" : s->second.name;
      const auto& md = m.channel->metadata;
      if (auto it = md.find("onestack_topic"); it != md.end()) c.onestack_topic = it->second;
      if (auto it = md.find("writer"); it != md.end()) c.writer = it->second;
      c.first = m.log_time;
    }
    ++c.count;
    c.bytes += m.data.size();
    c.first = std::min(c.first, m.log_time);
    c.last = std::max(c.last, m.log_time);
    f.first = any ? std::min(f.first, m.log_time) : m.log_time;
    f.last = any ? std::max(f.last, m.log_time) : m.log_time;
    any = true;
  });
  return f;
}

double rate(const ChannelStats& c) {
  return c.count > 1 && c.last > c.first ? static_cast<double>(c.count - 1) / (static_cast<double>(c.last - c.first) * 1e-9) : 0;
}

int bag_info(const fs::path& file, bool as_json, std::ostream& out, std::ostream& err) {
  mcap::Reader r(file);
  const FileStats f = read_stats(r);
  const double duration = f.last > f.first ? static_cast<double>(f.last - f.first) * 1e-9 : 0;
  std::uint64_t total = 0;
  for (const auto& [id, c] : f.channels) total += c.count;
  if (as_json) {
    json ch = json::array();
    for (const auto& [id, c] : f.channels)
      ch.push_back({{"id", id}, {"topic", c.topic}, {"type", c.type}, {"onestack_topic", c.onestack_topic},
                    {"writer", c.writer}, {"messages", c.count}, {"bytes", c.bytes}, {"rate_hz", rate(c)},
                    {"first_ns", c.first}, {"last_ns", c.last}});
    out << json{{"file", file.string()}, {"profile", r.profile()}, {"complete", f.scan.complete},
                {"stopped", f.scan.stopped}, {"chunks", f.scan.chunks}, {"messages", total},
                {"start_ns", f.first}, {"end_ns", f.last}, {"duration_s", duration}, {"channels", ch},
                {"metadata", r.metadata()}}
               .dump(2)
        << "\n";
  } else {
    out << "file:      " << file.string() << " (profile " << r.profile() << ", " << fs::file_size(file) << " bytes)\n"
        << "messages:  " << total << " in " << f.scan.chunks << " chunks, " << std::fixed << std::setprecision(3)
        << duration << " s (" << f.first * 1e-9 << " .. " << f.last * 1e-9 << ")\n";
    if (!f.scan.complete) out << "INCOMPLETE: " << f.scan.stopped << "\n";
    for (const auto& [name, values] : r.metadata()) {
      out << "metadata " << name << ":";
      for (const auto& [k, v] : values) out << " " << k << "=" << v;
      out << "\n";
    }
    out << std::left << std::setw(30) << "topic" << std::setw(34) << "type" << std::setw(10) << "messages" << std::setw(10)
        << "rate Hz" << "writer\n";
    for (const auto& [id, c] : f.channels) {
      std::ostringstream hz;
      hz << std::fixed << std::setprecision(2) << rate(c);
      out << std::setw(30) << c.topic << std::setw(34) << c.type << std::setw(10) << c.count << std::setw(10) << hz.str()
          << c.writer << "\n";
    }
  }
  (void)err;
  return f.scan.complete ? 0 : 1;
}

int bag_echo(const fs::path& file, const std::string& topic, long limit, std::ostream& out, std::ostream& err) {
  mcap::Reader r(file);
  std::map<std::uint16_t, std::unique_ptr<dds::CdrCodec>> codecs;
  long shown = 0, undecodable = 0;
  bool matched = false;
  std::string problem;
  const auto scan = r.scan([&](const mcap::MessageView& m) {
    if (limit > 0 && shown >= limit) return;
    const auto& md = m.channel->metadata;
    const auto ot = md.find("onestack_topic");
    // The in-process name selects its main channel (PoseStamped for a pose), the ROS name any.
    const bool by_ros = m.channel->topic == topic || m.channel->topic == "/" + topic;
    const bool by_ours = ot != md.end() && ot->second == topic && m.channel->topic == dds::ros_channel(dds::edge_dds_name(topic));
    if (!by_ros && !by_ours) return;
    matched = true;
    auto& codec = codecs[m.channel->id];
    if (!codec) {
      const auto s = r.schemas().find(m.channel->schema_id);
      const std::string schema = s == r.schemas().end() ? "" : s->second.name;
      const dds::TypeInfo* type = s == r.schemas().end() ? nullptr : dds::find_type(schema);
      if (!type || m.channel->message_encoding != "cdr") {
        problem = m.channel->topic + ": schema '" + schema + "' (" + m.channel->message_encoding +
                  ") is not one of onestack's DDS types: bag echo decodes only those";
        return;
      }
      // A file written with other .msg texts than ours decodes differently: say so.
      if (s->second.encoding == "ros2msg" && s->second.data != dds::ros2msg_schema(schema))
        err << "warning: " << m.channel->topic << ": the file's " << schema
            << " schema differs from this build's; decoding with this build's\n";
      codec = std::make_unique<dds::CdrCodec>(*type);
    }
    void* sample = codec->new_sample();
    json j{{"log_time_ns", m.log_time}, {"topic", m.channel->topic}, {"sequence", m.sequence}};
    if (codec->decode(m.data.data(), m.data.size(), sample)) {
      j["message"] = codec->type().to_json(sample);
    } else {
      j["error"] = codec->reason();
      ++undecodable;
    }
    codec->delete_sample(sample);
    out << j.dump() << "\n";
    ++shown;
  });
  if (!problem.empty()) err << "error: " << problem << "\n";
  if (!matched) {
    err << "error: no channel '" << topic << "' in " << file.string() << " (onestack bag info lists them)\n";
    return 1;
  }
  if (!scan.complete) err << "warning: " << scan.stopped << "\n";
  if (undecodable > 0) err << "error: " << undecodable << " messages did not decode\n";
  return problem.empty() && undecodable == 0 ? 0 : 1;
}

// ---- replay ----

// A message as compared: its time, size, sequence and a 64-bit FNV-1a of its bytes (the
// comparison keeps no payloads in memory).
struct Recorded {
  std::uint64_t t, size, hash;
  std::uint32_t sequence;
  bool operator==(const Recorded& o) const { return t == o.t && size == o.size && hash == o.hash; }
};
using Channels = std::map<std::string, std::vector<Recorded>>;  // by channel topic

std::uint64_t fnv1a(std::span<const std::uint8_t> b) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto c : b) h = (h ^ c) * 1099511628211ull;
  return h;
}

Channels messages_of(const fs::path& file, const std::set<std::string>& onestack_topics, mcap::ScanResult* result) {
  mcap::Reader r(file);
  Channels out;
  auto scan = r.scan([&](const mcap::MessageView& m) {
    const auto it = m.channel->metadata.find("onestack_topic");
    if (it == m.channel->metadata.end() || !onestack_topics.count(it->second)) return;
    out[m.channel->topic].push_back({m.log_time, m.data.size(), fnv1a(m.data), m.sequence});
  });
  if (result) *result = scan;
  return out;
}

// Messages the recording lost on a channel: gaps in the topic's sequence numbers.
std::uint64_t gaps(const std::vector<Recorded>& v) {
  std::uint64_t n = 0;
  for (std::size_t i = 1; i < v.size(); ++i)
    if (v[i].sequence > v[i - 1].sequence + 1) n += v[i].sequence - v[i - 1].sequence - 1;
  return n;
}

}  // namespace

int bag_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  if (argc < 4) {
    err << kBagUsage;
    return 2;
  }
  const std::string what = argv[2];
  const fs::path file = argv[3];
  try {
    if (what == "info") {
      bool as_json = false;
      for (int i = 4; i < argc; ++i) {
        if (std::string(argv[i]) == "--json") as_json = true;
        else throw std::invalid_argument(std::string("unknown option ") + argv[i]);
      }
      return bag_info(file, as_json, out, err);
    }
    if (what == "echo") {
      if (argc < 5) throw std::invalid_argument("echo needs a topic");
      long limit = 0;
      for (int i = 5; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--limit" && i + 1 < argc) limit = static_cast<long>(parse_number(a, argv[++i], 1, 1e12));
        else throw std::invalid_argument("unknown option " + a);
      }
      return bag_echo(file, argv[4], limit, out, err);
    }
    err << kBagUsage;
    return 2;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return 2;
  }
}

int replay_main(int argc, char** argv, std::ostream& out, std::ostream& err) {
  fs::path file, pipeline, scenario_file, out_dir;
  std::string vehicle;
  std::vector<std::string> replace;
  std::vector<fs::path> plugin_path;
  bool as_json = false;
  try {
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
        return argv[++i];
      };
      if (a == "--pipeline") pipeline = value();
      else if (a == "--scenario") scenario_file = value();
      else if (a == "--vehicle") vehicle = value();
      else if (a == "--replace") replace.push_back(value());
      else if (a == "--out") out_dir = value();
      else if (a == "--plugin-path") plugin_path.emplace_back(value());
      else if (a == "--json") as_json = true;
      else if (a.rfind("--", 0) == 0) throw std::invalid_argument("unknown option " + a);
      else if (file.empty()) file = a;
      else throw std::invalid_argument("unexpected argument " + a);
    }
    if (file.empty()) throw std::invalid_argument("no recording given");
    if (!vehicle.empty() && scenario_file.empty()) throw std::invalid_argument("--vehicle needs --scenario");
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n" << kReplayUsage;
    return 2;
  }
  try {
    file = fs::absolute(file);
    // How it was recorded: mcap_recorder's Metadata record (scenario run --record adds the
    // pipeline, scenario and vehicle), and the recorded topics with their writers.
    std::map<std::string, std::string> how;
    FileStats recorded;
    {
      mcap::Reader reader(file);
      recorded = read_stats(reader);
      if (auto it = reader.metadata().find("onestack"); it != reader.metadata().end()) how = it->second;
    }
    auto recorded_as = [&](const char* key) { return how.count(key) ? how.at(key) : std::string(); };
    if (pipeline.empty()) pipeline = recorded_as("pipeline");
    if (pipeline.empty()) throw std::invalid_argument(file.string() + " names no pipeline: give --pipeline");
    if (scenario_file.empty() && !recorded_as("scenario").empty()) {
      scenario_file = recorded_as("scenario");
      if (vehicle.empty()) vehicle = recorded_as("vehicle");
    }
    for (const auto& [key, given] : {std::pair{"scenario", scenario_file.string()}, std::pair{"vehicle", vehicle}})
      if (!recorded_as(key).empty() && !given.empty() && recorded_as(key) != given &&
          fs::weakly_canonical(recorded_as(key)) != fs::weakly_canonical(given))
        err << "warning: recorded with " << key << " " << recorded_as(key) << ", replayed with " << given << "\n";
    if (recorded_as("clock") == "system")
      err << "warning: recorded on the system clock: the replay runs the recorded inputs on the deterministic "
             "scheduler, and outputs that depended on real-time scheduling will differ\n";
    if (out_dir.empty()) out_dir = file.parent_path() / "replay";
    if (fs::weakly_canonical(out_dir / "replay.mcap") == fs::weakly_canonical(file))
      throw std::invalid_argument("--out: " + out_dir.string() + "/replay.mcap is the recording itself");
    fs::create_directories(out_dir);
    rt::PluginRegistry reg;
    rt::PipelineConfig cfg = rt::PipelineConfig::load(pipeline);
    std::vector<fs::path> extra = plugin_path;
    extra.insert(extra.end(), cfg.plugin_path.begin(), cfg.plugin_path.end());
    reg.scan(rt::PluginRegistry::default_search_path(extra));
    if (!scenario_file.empty()) {
      const auto s = scenario::Scenario::load(scenario_file);
      if (vehicle.empty()) vehicle = s.vehicles.empty() ? "" : s.vehicles.front();
      const fs::path vf = fs::absolute(s.vehicle_file(vehicle, vehicle_search_dirs(pipeline)));
      fill_scenario_run(cfg, reg, scenario_file, s, vf, out_dir);
    }
    std::set<std::string> recorded_topics;
    for (const auto& [id, c] : recorded.channels)
      if (!c.onestack_topic.empty()) recorded_topics.insert(c.onestack_topic);
    if (recorded_topics.empty()) throw std::invalid_argument(file.string() + ": no channel recorded by mcap_recorder");

    // The edge's components stay out: a replay neither talks to the live DDS domain nor listens
    // on the live view's port nor records over the trip (its own recorder is added below).
    std::erase_if(cfg.components, [&](const rt::ComponentConfig& c) {
      const bool edge = c.component == "dds_bridge" || c.component == "foxglove_ws" || c.component == "mcap_recorder";
      if (edge && c.component != "mcap_recorder") err << "note: " << c.name << " (" << c.component << ") is left out of the replay\n";
      return edge;
    });
    // The pipeline as it was: each component's stage, trigger and outputs (configured, not run).
    struct Original {
      std::string name, factory, stage;
      rt::Trigger trigger;
      std::vector<std::string> inputs, outputs;
    };
    std::vector<Original> original;
    {
      rt::Pipeline p(cfg, reg);
      for (const auto& s : p.slots())
        original.push_back({s->name(), s->factory_name(), s->stage(), s->trigger(), s->inputs(), s->outputs()});
    }
    std::set<std::string> replaced;
    for (const auto& o : original) {
      const bool chosen = replace.empty() ? (o.factory.rfind("sim_", 0) == 0 || o.stage == "localization")
                                          : std::find(replace.begin(), replace.end(), o.name) != replace.end();
      if (chosen) replaced.insert(o.name);
    }
    for (const auto& n : replace)
      if (!replaced.count(n)) throw std::invalid_argument("--replace " + n + ": no such component in " + pipeline.string());
    // Build the replay: stand-ins for replaced components with recorded outputs, the rest as is.
    std::set<std::string> fed, compared;
    std::vector<std::string> warnings;
    rt::PipelineConfig replay = cfg;
    replay.components.clear();
    for (std::size_t i = 0; i < cfg.components.size(); ++i) {
      const auto& c = cfg.components[i];
      const auto o = std::find_if(original.begin(), original.end(), [&](const Original& x) { return x.name == c.name; });
      if (o == original.end() || !replaced.count(c.name)) {
        replay.components.push_back(c);
        if (o != original.end())
          for (const auto& t : o->outputs)
            if (recorded_topics.count(t)) compared.insert(t);
        continue;
      }
      std::vector<std::string> play;
      for (const auto& t : o->outputs) {
        if (recorded_topics.count(t)) play.push_back(t);
        else {
          for (const auto& k : original)
            if (!replaced.count(k.name) && std::count(k.inputs.begin(), k.inputs.end(), t))
              warnings.push_back(k.name + " reads " + t + ", which " + c.name +
                                 " wrote and the recording does not hold: it stays silent in the replay");
        }
      }
      if (play.empty()) continue;  // nothing recorded of it: dropped
      if (o->trigger.kind != rt::Trigger::Kind::kPeriodic)
        throw std::invalid_argument("cannot stand in for " + c.name + ": it is not periodic (" + o->trigger.str() + ")");
      rt::ComponentConfig s;
      s.name = c.name;
      s.component = "mcap_player";
      s.has_trigger = true;
      s.trigger = o->trigger;
      s.priority = c.priority;
      s.where = c.where;
      s.params = YAML::Node(YAML::NodeType::Map);
      s.params["file"] = file.string();
      for (const auto& t : play) s.params["topics"].push_back(t), fed.insert(t);
      replay.components.push_back(std::move(s));
    }
    std::vector<std::string> to_compare(compared.begin(), compared.end());
    if (to_compare.empty()) throw std::invalid_argument("nothing to compare: no recorded topic is written by a kept component");
    // The recorder never overwrites: an earlier replay's files go first.
    for (const auto& e : fs::directory_iterator(out_dir))
      if (e.path().extension() == ".mcap" && e.path().stem().string().rfind("replay", 0) == 0) fs::remove(e.path());
    {
      rt::ComponentConfig r;
      r.name = "replay_recorder";
      r.component = "mcap_recorder";
      r.params = YAML::Node(YAML::NodeType::Map);
      r.params["file"] = (fs::absolute(out_dir) / "replay.mcap").string();
      r.params["on_full"] = "wait";
      for (const auto& t : to_compare) r.params["topics"].push_back(t);
      replay.components.push_back(std::move(r));
    }
    for (const auto& w : warnings) err << "warning: " << w << "\n";
    // Run it as long as the recording lasts.
    {
      // The clock starts where the recorded run's did, so periodic steps fall at the same times.
      std::int64_t start = 0;
      if (auto v = rt::parse_int(recorded_as("start_ns")); v) start = *v;
      else if (recorded.first > 0 && recorded_as("clock") == "system") start = static_cast<std::int64_t>(recorded.first);
      if (replay.scheduler.mode != "deterministic")
        err << "note: " << pipeline.string() << " runs " << replay.scheduler.mode << ": the replay uses the deterministic scheduler\n";
      replay.scheduler.mode = "deterministic";
      rt::Pipeline p(std::move(replay), reg, std::make_unique<rt::SimulatedClock>(rt::Time(start)));
      topics::apply_topic_table(p);
      const rt::Time t0 = p.clock().now();
      const auto end = rt::Time(static_cast<std::int64_t>(recorded.last));
      rt::make_scheduler(p.config().scheduler)->run(p, end > t0 ? end - t0 : rt::Duration(1));
    }
    // Compare per channel.
    const std::set<std::string> compare_set(compared.begin(), compared.end());
    mcap::ScanResult again_scan;
    const Channels before = messages_of(file, compare_set, nullptr);
    const Channels after = messages_of(out_dir / "replay.mcap", compare_set, &again_scan);
    std::set<std::string> names;
    for (const auto& [k, v] : before) names.insert(k);
    for (const auto& [k, v] : after) names.insert(k);
    json report = json::array();
    bool all_equal = true;
    for (const auto& n : names) {
      const auto& a = before.count(n) ? before.at(n) : std::vector<Recorded>{};
      const auto& b = after.count(n) ? after.at(n) : std::vector<Recorded>{};
      json r{{"topic", n}, {"recorded", a.size()}, {"replayed", b.size()}};
      std::size_t i = 0;
      for (; i < std::min(a.size(), b.size()); ++i)
        if (!(a[i] == b[i])) break;
      const bool equal = i == a.size() && i == b.size();
      r["equal"] = equal;
      if (!equal) {
        all_equal = false;
        r["first_difference"] = i;
        const std::uint64_t t = i < a.size() ? a[i].t : b[i].t;
        r["at_s"] = static_cast<double>(t) * 1e-9;
        r["why"] = i >= a.size()   ? "extra messages in the replay"
                   : i >= b.size() ? "messages missing in the replay"
                   : a[i].t != b[i].t ? "published at another time"
                                      : "payload differs";
        if (const auto lost = gaps(a); lost > 0)
          r["why"] = r["why"].get<std::string>() + " (the recording lost " + std::to_string(lost) +
                     " messages of this channel: gaps in its sequence numbers)";
      }
      report.push_back(r);
    }
    std::ofstream(out_dir / "diff.json") << report.dump(2) << "\n";
    if (as_json) {
      out << json{{"equal", all_equal}, {"replay", (out_dir / "replay.mcap").string()}, {"fed", fed}, {"topics", report}}.dump(2)
          << "\n";
    } else {
      out << "fed from the recording: ";
      for (const auto& t : fed) out << t << " ";
      out << "\n" << std::left << std::setw(30) << "channel" << std::setw(10) << "recorded" << std::setw(10) << "replayed"
          << "result\n";
      for (const auto& r : report) {
        out << std::setw(30) << r["topic"].get<std::string>() << std::setw(10) << r["recorded"].get<std::size_t>()
            << std::setw(10) << r["replayed"].get<std::size_t>();
        if (r["equal"].get<bool>()) out << "equal\n";
        else
          out << "differs from #" << r["first_difference"].get<std::size_t>() << " (" << r["at_s"].get<double>()
              << " s): " << r["why"].get<std::string>() << "\n";
      }
      out << (all_equal ? "replay equal to the recording\n" : "replay differs\n") << "report: " << (out_dir / "diff.json").string()
          << "\n";
    }
    return all_equal ? 0 : 1;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace onestack::cli
