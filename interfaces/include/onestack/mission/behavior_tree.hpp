#pragma once
// A small behaviour-tree engine for mission control (paper Sec. II-F; docs/behavior_tree.md).
// A tree is a YAML file; its leaves are the host's actions and conditions (registered by
// name) and a few built-ins on a blackboard. Ticked by the host, e.g. once per step of the
// mission stage; the engine itself keeps no clock: each tick gets the time.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "onestack/runtime/error.hpp"

namespace onestack::bt {

enum class Status { kSuccess, kFailure, kRunning };
const char* to_string(Status s);

using Value = std::variant<bool, double, std::string>;

// Named values the tree and the host share.
class Blackboard {
 public:
  void set(const std::string& key, Value v) { values_[key] = std::move(v); }
  const Value* find(const std::string& key) const {
    auto it = values_.find(key);
    return it == values_.end() ? nullptr : &it->second;
  }
  bool get_bool(const std::string& key, bool fallback = false) const {
    const Value* v = find(key);
    return v && std::holds_alternative<bool>(*v) ? std::get<bool>(*v) : fallback;
  }
  double get_double(const std::string& key, double fallback = 0) const {
    const Value* v = find(key);
    return v && std::holds_alternative<double>(*v) ? std::get<double>(*v) : fallback;
  }
  std::string get_string(const std::string& key, const std::string& fallback = "") const {
    const Value* v = find(key);
    return v && std::holds_alternative<std::string>(*v) ? std::get<std::string>(*v) : fallback;
  }
  void erase(const std::string& key) { values_.erase(key); }

 private:
  std::map<std::string, Value> values_;
};

struct TickContext {
  double now = 0;  // s, the host's clock
  Blackboard& blackboard;
};

// The host's leaves. An action may return kRunning and is then ticked again next time;
// `halt` (optional) is called when the tree abandons it while running.
struct Action {
  std::function<Status(TickContext&)> tick;
  std::function<void()> halt;
};
using Condition = std::function<bool(TickContext&)>;

class Registry {
 public:
  Registry& action(const std::string& name, Action a);
  Registry& action(const std::string& name, std::function<Status(TickContext&)> tick) { return action(name, Action{std::move(tick), {}}); }
  Registry& condition(const std::string& name, Condition c);
  const Action* find_action(const std::string& name) const;
  const Condition* find_condition(const std::string& name) const;
  std::string names() const;  // "actions: a, b; conditions: c" for error messages

 private:
  std::map<std::string, Action> actions_;
  std::map<std::string, Condition> conditions_;
};

class Node {
 public:
  virtual ~Node() = default;
  Status tick(TickContext& ctx);
  // Abandons a running node (and its running children); it starts afresh at its next tick.
  void halt();
  Status status() const { return status_; }
  bool idle() const { return !running_; }
  const std::string& kind() const { return kind_; }
  const std::string& label() const { return label_; }  // the leaf's name or the kind
  const std::vector<std::unique_ptr<Node>>& children() const { return children_; }

 protected:
  Node(std::string kind, std::string label) : kind_(std::move(kind)), label_(std::move(label)) {}
  virtual Status on_tick(TickContext& ctx) = 0;
  virtual void on_halt() {}
  void halt_children(std::size_t from = 0);
  std::vector<std::unique_ptr<Node>> children_;

 private:
  friend class Tree;
  std::string kind_, label_;
  Status status_ = Status::kFailure;
  bool running_ = false;
};

class Tree {
 public:
  // From YAML: `root:` holds the tree (docs/behavior_tree.md). Unknown kinds, leaves the
  // registry lacks and bad parameters are refused with file:line:column.
  static Tree parse(const YAML::Node& document, const std::string& file, const Registry& registry);
  static Tree load(const std::string& path, const Registry& registry);

  Status tick(double now);
  void halt();
  Blackboard& blackboard() { return blackboard_; }
  const Node& root() const { return *root_; }
  // One line per node, indented, with its last status: for logs and reports.
  std::string describe() const;

 private:
  std::unique_ptr<Node> root_;
  Blackboard blackboard_;
};

}  // namespace onestack::bt
