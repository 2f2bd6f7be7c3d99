// The behaviour-tree engine (onestack/mission/behavior_tree.hpp, docs/behavior_tree.md).
#include <catch2/catch.hpp>

#include "onestack/mission/behavior_tree.hpp"

using namespace onestack;
using bt::Status;

namespace {
// A scripted action: returns its script's statuses in turn (the last one repeats) and
// counts its ticks and halts.
struct Script {
  std::vector<Status> out;
  int ticks = 0, halts = 0;
  bt::Action action() {
    return {[this](bt::TickContext&) { return out[std::min<std::size_t>(ticks++, out.size() - 1)]; }, [this] { ++halts; }};
  }
};
bt::Tree tree(const std::string& yaml, const bt::Registry& r) { return bt::Tree::parse(YAML::Load(yaml), "tree.yaml", r); }
std::string error(const std::string& yaml, const bt::Registry& r) {
  try {
    tree(yaml, r);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}
constexpr Status S = Status::kSuccess, F = Status::kFailure, R = Status::kRunning;
}  // namespace

TEST_CASE("sequence: children in order, the first failure fails it, a running child resumes without re-ticking the ones before") {
  Script a{{S}}, b{{R, R, S}}, c{{S}};
  bt::Registry reg;
  reg.action("a", a.action()).action("b", b.action()).action("c", c.action());
  auto t = tree("root: {sequence: [{action: a}, {action: b}, {action: c}]}", reg);
  CHECK(t.tick(0) == R);
  CHECK(t.tick(1) == R);
  CHECK(t.tick(2) == S);
  CHECK(a.ticks == 1);  // memory: not ticked again while b ran
  CHECK(b.ticks == 3);
  CHECK(c.ticks == 1);
  Script x{{F}}, y{{S}};
  reg.action("x", x.action()).action("y", y.action());
  auto u = tree("root: {sequence: [{action: x}, {action: y}]}", reg);
  CHECK(u.tick(0) == F);
  CHECK(y.ticks == 0);
}

TEST_CASE("reactive sequence: conditions are checked every tick, a running action is halted when one fails") {
  bool ok = true;
  Script drive{{R}};
  bt::Registry reg;
  reg.condition("localization_ok", [&](bt::TickContext&) { return ok; }).action("drive", drive.action());
  auto t = tree("root: {reactive_sequence: [{condition: localization_ok}, {action: drive}]}", reg);
  CHECK(t.tick(0) == R);
  CHECK(t.tick(1) == R);
  ok = false;
  CHECK(t.tick(2) == F);
  CHECK(drive.halts == 1);
  CHECK(drive.ticks == 2);
  // The same tree with memory keeps driving: the condition is not looked at again.
  Script d2{{R}};
  reg.action("drive2", d2.action());
  ok = true;
  auto m = tree("root: {sequence: [{condition: localization_ok}, {action: drive2}]}", reg);
  CHECK(m.tick(0) == R);
  ok = false;
  CHECK(m.tick(1) == R);
  CHECK(d2.halts == 0);
}

TEST_CASE("fallback: the first success wins, all failing fails it") {
  Script a{{F}}, b{{S}}, c{{S}};
  bt::Registry reg;
  reg.action("a", a.action()).action("b", b.action()).action("c", c.action());
  auto t = tree("root: {fallback: [{action: a}, {action: b}, {action: c}]}", reg);
  CHECK(t.tick(0) == S);
  CHECK(c.ticks == 0);
  auto all = tree("root: {fallback: [{action: a}, {inverter: {action: b}}]}", reg);
  CHECK(all.tick(0) == F);
}

TEST_CASE("parallel: success once enough children succeeded, failure once that cannot happen, then the rest is halted") {
  Script a{{S}}, b{{R, S}}, c{{R}};
  bt::Registry reg;
  reg.action("a", a.action()).action("b", b.action()).action("c", c.action());
  auto t = tree("root: {parallel: {success: 2, children: [{action: a}, {action: b}, {action: c}]}}", reg);
  CHECK(t.tick(0) == R);
  CHECK(t.tick(1) == S);  // a and b
  CHECK(a.ticks == 1);    // a done: not ticked again
  CHECK(c.halts == 1);    // c still running: halted
  Script f1{{F}}, f2{{F}}, r{{R}};
  reg.action("f1", f1.action()).action("f2", f2.action()).action("r", r.action());
  auto u = tree("root: {parallel: {success: 2, children: [{action: f1}, {action: f2}, {action: r}]}}", reg);
  CHECK(u.tick(0) == F);  // two of three failed: 2 successes are out of reach
  CHECK(r.halts == 1);
}

TEST_CASE("decorators: inverter, force, retry, repeat, timeout") {
  Script flaky{{F, F, S}}, once{{S}}, slow{{R}}, bad{{F}};
  bt::Registry reg;
  reg.action("flaky", flaky.action()).action("once", once.action()).action("slow", slow.action()).action("bad", bad.action());
  auto retry = tree("root: {retry: {times: 3, child: {action: flaky}}}", reg);
  CHECK(retry.tick(0) == R);
  CHECK(retry.tick(1) == R);
  CHECK(retry.tick(2) == S);
  auto give_up = tree("root: {retry: {times: 2, child: {action: bad}}}", reg);
  CHECK(give_up.tick(0) == R);
  CHECK(give_up.tick(1) == F);
  CHECK(bad.ticks == 2);
  auto repeat = tree("root: {repeat: {times: 3, child: {action: once}}}", reg);
  CHECK(repeat.tick(0) == R);
  CHECK(repeat.tick(1) == R);
  CHECK(repeat.tick(2) == S);
  CHECK(once.ticks == 3);
  auto timeout = tree("root: {timeout: {seconds: 2.0, child: {action: slow}}}", reg);
  CHECK(timeout.tick(10.0) == R);
  CHECK(timeout.tick(11.9) == R);
  CHECK(timeout.tick(12.1) == F);
  CHECK(slow.halts == 1);
  // retry forever: fails keep it running; a timeout above it ends it.
  auto forever = tree("root: {timeout: {seconds: 5.0, child: {retry: {times: forever, child: {action: bad}}}}}", reg);
  bad.ticks = 0;
  for (int t = 0; t < 5; ++t) CHECK(forever.tick(t) == R);
  CHECK(bad.ticks == 5);
  CHECK(forever.tick(5.5) == F);
  auto forced = tree("root: {force_success: {action: bad}}", reg);
  CHECK(forced.tick(0) == S);
  auto failed = tree("root: {force_failure: {action: once}}", reg);
  CHECK(failed.tick(0) == F);
}

TEST_CASE("blackboard: set and check, wait") {
  bt::Registry reg;
  auto t = tree(R"(
root:
  sequence:
    - set: {key: mode, value: driving}
    - check: {key: mode, equals: driving}
    - set: {key: tries, value: 2}
    - wait: 1.5
    - check: {key: ready, equals: true}
)",
                reg);
  CHECK(t.tick(0) == R);  // waiting
  CHECK(t.blackboard().get_string("mode") == "driving");
  CHECK(t.blackboard().get_double("tries") == 2.0);
  CHECK(t.tick(1.0) == R);
  CHECK(t.tick(1.6) == F);  // ready is not set
  t.blackboard().set("ready", true);
  CHECK(t.tick(2.0) == R);   // a fresh run: waits again
  CHECK(t.tick(3.6) == S);
  t.blackboard().set("ready", std::string("true"));  // a text is not the boolean
  t.tick(4.0);
  CHECK(t.tick(6.0) == F);
}

TEST_CASE("a mission-preparation tree from YAML: preparation, then driving while localization holds") {
  bool localized = false, map_loaded = false, route_ok = true;
  Script drive{{R}};
  int loads = 0;
  bt::Registry reg;
  reg.condition("localization_ok", [&](bt::TickContext&) { return localized; })
      .condition("map_loaded", [&](bt::TickContext&) { return map_loaded; })
      .condition("route_valid", [&](bt::TickContext&) { return route_ok; })
      .action("load_map", [&](bt::TickContext&) {
        map_loaded = ++loads >= 2;
        return map_loaded ? S : F;
      })
      .action("drive", drive.action());
  auto t = tree(R"(
root:
  sequence:
    - retry: {times: 3, child: {fallback: [{condition: map_loaded}, {action: load_map}]}}
    - timeout: {seconds: 10, child: {reactive_sequence: [{condition: localization_ok}]}}
    - reactive_sequence: [{condition: localization_ok}, {condition: route_valid}, {action: drive}]
)",
                reg);
  CHECK(t.tick(0) == R);  // the map failed once: retried
  CHECK(t.tick(1) == F);  // the map loaded; localization not OK
  CHECK(loads == 2);
  localized = true;
  CHECK(t.tick(2) == R);  // driving
  CHECK(t.describe().find("action drive: RUNNING") != std::string::npos);
  route_ok = false;
  CHECK(t.tick(3) == F);
  CHECK(drive.halts == 1);
}

TEST_CASE("bad trees are refused with the place and the reason") {
  bt::Registry reg;
  reg.action("go", [](bt::TickContext&) { return S; });
  CHECK(error("root: {sequnce: [{action: go}]}", reg).find("tree.yaml:1:8: unknown node kind 'sequnce'") == 0);
  CHECK(error("root: {action: fly}", reg).find("unknown action 'fly' (actions: go; conditions: none)") != std::string::npos);
  CHECK(error("root: {sequence: []}", reg).find("sequence: give a non-empty list of children") != std::string::npos);
  CHECK(error("root: {parallel: {success: 3, children: [{action: go}]}}", reg).find("success 3 exceeds its 1 children") !=
        std::string::npos);
  CHECK(error("root: {retry: {times: 0, child: {action: go}}}", reg).find("retry: times (a whole number or forever) must be in") != std::string::npos);
  CHECK(error("root: {retry: {times: 2.5, child: {action: go}}}", reg).find("whole number") != std::string::npos);
  CHECK(error("root: {retry: {times: always, child: {action: go}}}", reg).find("a number is needed") != std::string::npos);
  CHECK(error("root: {retry: {times: 2}}", reg).find("retry: 'child' is missing") != std::string::npos);
  CHECK(error("root: {timeout: {seconds: .nan, child: {action: go}}}", reg).find("timeout: seconds must be in") != std::string::npos);
  CHECK(error("root: {action: go, condition: x}", reg).find("a tree node is a map with one key") != std::string::npos);
  CHECK(error("tree: {action: go}", reg).find("a behaviour tree file has a 'root:' node") != std::string::npos);
  CHECK(error("root: {check: {key: k, equals: [1]}}", reg).find("equals must be a scalar") != std::string::npos);
}
