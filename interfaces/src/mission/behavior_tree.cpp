#include "onestack/mission/behavior_tree.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "onestack/runtime/pipeline_config.hpp"

namespace onestack::bt {

namespace rt = onestack::runtime;

const char* to_string(Status s) {
  switch (s) {
    case Status::kSuccess: return "SUCCESS";
    case Status::kFailure: return "FAILURE";
    case Status::kRunning: return "RUNNING";
  }
  return "?";
}

Registry& Registry::action(const std::string& name, Action a) {
  actions_[name] = std::move(a);
  return *this;
}
Registry& Registry::condition(const std::string& name, Condition c) {
  conditions_[name] = std::move(c);
  return *this;
}
const Action* Registry::find_action(const std::string& name) const {
  auto it = actions_.find(name);
  return it == actions_.end() ? nullptr : &it->second;
}
const Condition* Registry::find_condition(const std::string& name) const {
  auto it = conditions_.find(name);
  return it == conditions_.end() ? nullptr : &it->second;
}
std::string Registry::names() const {
  std::string a, c;
  for (const auto& [k, v] : actions_) a += (a.empty() ? "" : ", ") + k;
  for (const auto& [k, v] : conditions_) c += (c.empty() ? "" : ", ") + k;
  return "actions: " + (a.empty() ? std::string("none") : a) + "; conditions: " + (c.empty() ? std::string("none") : c);
}

Status Node::tick(TickContext& ctx) {
  running_ = true;
  status_ = on_tick(ctx);
  if (status_ != Status::kRunning) running_ = false;
  return status_;
}

void Node::halt() {
  if (!running_) return;
  on_halt();
  halt_children();
  running_ = false;
}

void Node::halt_children(std::size_t from) {
  for (std::size_t i = from; i < children_.size(); ++i) children_[i]->halt();
}

namespace {

// sequence / fallback. With memory: a running child is resumed next tick without re-ticking
// the ones before it. Reactive: every tick starts at the first child, and a running child
// after one that now decides is halted.
class Serial final : public Node {
 public:
  Serial(std::string kind, bool sequence, bool reactive) : Node(kind, kind), sequence_(sequence), reactive_(reactive) {}
  void add(std::unique_ptr<Node> c) { children_.push_back(std::move(c)); }

 protected:
  Status on_tick(TickContext& ctx) override {
    const Status go_on = sequence_ ? Status::kSuccess : Status::kFailure;  // the result that moves to the next child
    for (std::size_t i = reactive_ ? 0 : next_; i < children_.size(); ++i) {
      const Status s = children_[i]->tick(ctx);
      if (s == Status::kRunning) {
        if (reactive_) halt_children(i + 1);
        next_ = i;
        return s;
      }
      if (s != go_on) {
        halt_children(i + 1);
        next_ = 0;
        return s;
      }
    }
    next_ = 0;
    return go_on;
  }
  void on_halt() override { next_ = 0; }

 private:
  bool sequence_, reactive_;
  std::size_t next_ = 0;
};

// Ticks every child not yet done; succeeds once `success` of them succeeded, fails once
// that can no longer happen; then halts the ones still running.
class Parallel final : public Node {
 public:
  explicit Parallel(std::size_t success) : Node("parallel", "parallel"), success_(success) {}
  void add(std::unique_ptr<Node> c) {
    children_.push_back(std::move(c));
    done_.push_back(false);
  }

 protected:
  Status on_tick(TickContext& ctx) override {
    for (std::size_t i = 0; i < children_.size(); ++i) {
      if (done_[i]) continue;
      const Status s = children_[i]->tick(ctx);
      if (s == Status::kSuccess) ++succeeded_, done_[i] = true;
      if (s == Status::kFailure) ++failed_, done_[i] = true;
    }
    Status result = Status::kRunning;
    if (succeeded_ >= success_) result = Status::kSuccess;
    else if (failed_ > children_.size() - success_) result = Status::kFailure;
    if (result != Status::kRunning) {
      halt_children();
      reset();
    }
    return result;
  }
  void on_halt() override { reset(); }

 private:
  void reset() {
    succeeded_ = failed_ = 0;
    done_.assign(children_.size(), false);
  }
  std::size_t success_, succeeded_ = 0, failed_ = 0;
  std::vector<bool> done_;
};

class Decorator : public Node {
 public:
  Decorator(std::string kind, std::unique_ptr<Node> child) : Node(kind, kind) { children_.push_back(std::move(child)); }

 protected:
  Node& child() { return *children_.front(); }
};

class Inverter final : public Decorator {
 public:
  using Decorator::Decorator;

 protected:
  Status on_tick(TickContext& ctx) override {
    const Status s = child().tick(ctx);
    return s == Status::kRunning ? s : s == Status::kSuccess ? Status::kFailure : Status::kSuccess;
  }
};

class Force final : public Decorator {
 public:
  Force(std::string kind, std::unique_ptr<Node> child, Status to) : Decorator(std::move(kind), std::move(child)), to_(to) {}

 protected:
  Status on_tick(TickContext& ctx) override {
    const Status s = child().tick(ctx);
    return s == Status::kRunning ? s : to_;
  }

 private:
  Status to_;
};

// retry: a failed child is tried again at the next tick, `times` tries in all.
// repeat: a succeeded child is run again at the next tick, `times` runs in all.
// `times` 0 (YAML `forever`): without end (a timeout above bounds it).
class Counted final : public Decorator {
 public:
  Counted(std::string kind, std::unique_ptr<Node> child, int times, bool retry)
      : Decorator(std::move(kind), std::move(child)), times_(times), retry_(retry) {}

 protected:
  Status on_tick(TickContext& ctx) override {
    const Status s = child().tick(ctx);
    if (s == Status::kRunning) return s;
    const Status again = retry_ ? Status::kFailure : Status::kSuccess;
    if (s == again && (times_ == 0 || ++count_ < times_)) return Status::kRunning;
    count_ = 0;
    return s;
  }
  void on_halt() override { count_ = 0; }

 private:
  int times_, count_ = 0;
  bool retry_;
};

// Fails (and halts the child) once the child has run longer than `seconds`.
class Timeout final : public Decorator {
 public:
  Timeout(std::unique_ptr<Node> child, double seconds) : Decorator("timeout", std::move(child)), seconds_(seconds) {}

 protected:
  Status on_tick(TickContext& ctx) override {
    if (!started_) started_ = true, since_ = ctx.now;
    if (ctx.now - since_ > seconds_) {
      child().halt();
      started_ = false;
      return Status::kFailure;
    }
    const Status s = child().tick(ctx);
    if (s != Status::kRunning) started_ = false;
    return s;
  }
  void on_halt() override { started_ = false; }

 private:
  double seconds_, since_ = 0;
  bool started_ = false;
};

class ActionNode final : public Node {
 public:
  ActionNode(const std::string& name, const Action& a) : Node("action", name), a_(a) {}

 protected:
  Status on_tick(TickContext& ctx) override { return a_.tick(ctx); }
  void on_halt() override {
    if (a_.halt) a_.halt();
  }

 private:
  Action a_;
};

class ConditionNode final : public Node {
 public:
  ConditionNode(const std::string& name, const Condition& c) : Node("condition", name), c_(c) {}

 protected:
  Status on_tick(TickContext& ctx) override { return c_(ctx) ? Status::kSuccess : Status::kFailure; }

 private:
  Condition c_;
};

// check: the blackboard's `key` holds `equals` (same type and value).
class Check final : public Node {
 public:
  Check(std::string key, Value equals) : Node("check", key), key_(std::move(key)), equals_(std::move(equals)) {}

 protected:
  Status on_tick(TickContext& ctx) override {
    const Value* v = ctx.blackboard.find(key_);
    return v && *v == equals_ ? Status::kSuccess : Status::kFailure;
  }

 private:
  std::string key_;
  Value equals_;
};

class Set final : public Node {
 public:
  Set(std::string key, Value value) : Node("set", key), key_(std::move(key)), value_(std::move(value)) {}

 protected:
  Status on_tick(TickContext& ctx) override {
    ctx.blackboard.set(key_, value_);
    return Status::kSuccess;
  }

 private:
  std::string key_;
  Value value_;
};

class Wait final : public Node {
 public:
  explicit Wait(double seconds) : Node("wait", "wait"), seconds_(seconds) {}

 protected:
  Status on_tick(TickContext& ctx) override {
    if (!started_) started_ = true, since_ = ctx.now;
    if (ctx.now - since_ < seconds_) return Status::kRunning;
    started_ = false;
    return Status::kSuccess;
  }
  void on_halt() override { started_ = false; }

 private:
  double seconds_, since_ = 0;
  bool started_ = false;
};

// ---- YAML ------------------------------------------------------------------------------

struct Parser {
  const std::string& file;
  const Registry& registry;

  [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const { throw rt::ConfigError(rt::location_of(n, file), what); }

  static Value value_of(const YAML::Node& n) {
    const std::string s = n.Scalar();
    if (s == "true") return true;
    if (s == "false") return false;
    try {
      std::size_t used = 0;
      const double d = std::stod(s, &used);
      if (used == s.size() && std::isfinite(d)) return d;
    } catch (const std::exception&) {
    }
    return s;
  }
  std::string name_of(const YAML::Node& n, const std::string& what) const {
    if (!n || !n.IsScalar() || n.Scalar().empty()) fail(n, what + ": give a name");
    return n.Scalar();
  }
  YAML::Node need(const YAML::Node& map, const char* key, const std::string& kind) const {
    YAML::Node found = map[key];
    if (!found) fail(map, kind + ": '" + key + "' is missing");
    return found;
  }
  void only(const YAML::Node& map, const std::set<std::string>& keys, const std::string& kind) const {
    for (const auto& kv : map) {
      const std::string k = kv.first.Scalar();
      if (!keys.count(k)) fail(kv.first, kind + ": unknown key '" + k + "'");
    }
  }
  double number(const YAML::Node& n, const std::string& what, double lo, double hi) const {
    double v = 0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, what + ": a number is needed");
    }
    if (!(v >= lo && v <= hi)) fail(n, what + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }
  int count(const YAML::Node& n, const std::string& what) const {
    const double v = number(n, what, 1, 1e6);
    if (v != std::floor(v)) fail(n, what + " must be a whole number");
    return static_cast<int>(v);
  }

  std::unique_ptr<Node> node(const YAML::Node& n) const {
    if (!n || !n.IsMap() || n.size() != 1)
      fail(n, "a tree node is a map with one key, its kind (sequence, reactive_sequence, fallback, reactive_fallback, "
              "parallel, inverter, force_success, force_failure, retry, repeat, timeout, action, condition, check, set, "
              "wait)");
    const auto kv = *n.begin();
    const std::string kind = kv.first.Scalar();
    const YAML::Node& v = kv.second;
    if (kind == "sequence" || kind == "reactive_sequence" || kind == "fallback" || kind == "reactive_fallback") {
      if (!v.IsSequence() || v.size() == 0) fail(v, kind + ": give a non-empty list of children");
      auto s = std::make_unique<Serial>(kind, kind.find("sequence") != std::string::npos, kind.rfind("reactive_", 0) == 0);
      for (const auto& c : v) s->add(node(c));
      return s;
    }
    if (kind == "parallel") {
      if (!v.IsMap()) fail(v, "parallel: give {success: N, children: [...]}");
      only(v, {"success", "children"}, kind);
      const YAML::Node children = need(v, "children", kind);
      if (!children.IsSequence() || children.size() == 0) fail(children, "parallel: give a non-empty list of children");
      const YAML::Node success = need(v, "success", kind);
      const int k = count(success, "parallel: success");
      if (static_cast<std::size_t>(k) > children.size())
        fail(success, "parallel: success " + std::to_string(k) + " exceeds its " + std::to_string(children.size()) + " children");
      auto p = std::make_unique<Parallel>(static_cast<std::size_t>(k));
      for (const auto& c : children) p->add(node(c));
      return p;
    }
    if (kind == "inverter") return std::make_unique<Inverter>(kind, node(v));
    if (kind == "force_success") return std::make_unique<Force>(kind, node(v), Status::kSuccess);
    if (kind == "force_failure") return std::make_unique<Force>(kind, node(v), Status::kFailure);
    if (kind == "retry" || kind == "repeat") {
      if (!v.IsMap()) fail(v, kind + ": give {times: N, child: NODE}");
      only(v, {"times", "child"}, kind);
      const YAML::Node t = need(v, "times", kind);
      const int times = t.IsScalar() && t.Scalar() == "forever" ? 0 : count(t, kind + ": times (a whole number or forever)");
      return std::make_unique<Counted>(kind, node(need(v, "child", kind)), times, kind == "retry");
    }
    if (kind == "timeout") {
      if (!v.IsMap()) fail(v, "timeout: give {seconds: S, child: NODE}");
      only(v, {"seconds", "child"}, kind);
      const double s = number(need(v, "seconds", kind), "timeout: seconds", 1e-3, 1e6);
      return std::make_unique<Timeout>(node(need(v, "child", kind)), s);
    }
    if (kind == "action") {
      const std::string name = name_of(v, kind);
      const Action* a = registry.find_action(name);
      if (!a) fail(v, "unknown action '" + name + "' (" + registry.names() + ")");
      return std::make_unique<ActionNode>(name, *a);
    }
    if (kind == "condition") {
      const std::string name = name_of(v, kind);
      const Condition* c = registry.find_condition(name);
      if (!c) fail(v, "unknown condition '" + name + "' (" + registry.names() + ")");
      return std::make_unique<ConditionNode>(name, *c);
    }
    if (kind == "check" || kind == "set") {
      const char* what = kind == "check" ? "equals" : "value";
      if (!v.IsMap()) fail(v, kind + ": give {key: K, " + what + ": V}");
      only(v, {"key", what}, kind);
      const std::string key = name_of(need(v, "key", kind), kind + ": key");
      const YAML::Node val = need(v, what, kind);
      if (!val.IsScalar()) fail(val, kind + ": " + what + " must be a scalar (true, false, a number or a text)");
      if (kind == "check") return std::make_unique<Check>(key, value_of(val));
      return std::make_unique<Set>(key, value_of(val));
    }
    if (kind == "wait") return std::make_unique<Wait>(number(v, "wait (seconds)", 0, 1e6));
    fail(kv.first, "unknown node kind '" + kind + "'");
  }
};

void describe_into(const Node& n, int depth, std::ostringstream& out) {
  out << std::string(static_cast<std::size_t>(depth) * 2, ' ') << n.kind();
  if (n.label() != n.kind()) out << " " << n.label();
  out << ": " << (n.idle() ? to_string(n.status()) : "RUNNING") << "\n";
  for (const auto& c : n.children()) describe_into(*c, depth + 1, out);
}

}  // namespace

Tree Tree::parse(const YAML::Node& document, const std::string& file, const Registry& registry) {
  if (!document.IsMap() || !document["root"]) throw rt::ConfigError(rt::location_of(document, file), "a behaviour tree file has a 'root:' node");
  for (const auto& kv : document)
    if (kv.first.Scalar() != "root")
      throw rt::ConfigError(rt::location_of(kv.first, file), "unknown key '" + kv.first.Scalar() + "' (a tree file has 'root:')");
  Tree t;
  t.root_ = Parser{file, registry}.node(document["root"]);
  return t;
}

Tree Tree::load(const std::string& path, const Registry& registry) { return parse(rt::load_yaml_file(path), path, registry); }

Status Tree::tick(double now) {
  TickContext ctx{now, blackboard_};
  return root_->tick(ctx);
}

void Tree::halt() { root_->halt(); }

std::string Tree::describe() const {
  std::ostringstream out;
  describe_into(*root_, 0, out);
  return out.str();
}

}  // namespace onestack::bt
