#pragma once
// The onestack commands, callable from main() and from tests.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace onestack::runtime {
class Pipeline;
}

namespace onestack::cli {

// While one lives, SIGINT and SIGTERM are caught: interrupted() turns true and the
// pipeline handed to stop_on_interrupt() (if any) is asked to stop. The handlers from
// before come back when it ends. A signal before stop_on_interrupt() is not lost: the
// pipeline is stopped as soon as it is handed over.
class InterruptScope {
 public:
  InterruptScope();
  ~InterruptScope();
  InterruptScope(const InterruptScope&) = delete;
  InterruptScope& operator=(const InterruptScope&) = delete;
  void stop_on_interrupt(runtime::Pipeline* pipeline);  // null: none any more

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};
bool interrupted();

struct Options {
  bool json = false;
  double duration_s = 0;  // 0 = until Ctrl-C
  std::vector<std::filesystem::path> plugin_path;
  std::vector<std::string> args;  // positional
};

// Each returns the process exit code; results go to `out`, errors to `err`.
int cmd_run(const Options& o, std::ostream& out, std::ostream& err);
int cmd_check(const Options& o, std::ostream& out, std::ostream& err);
int cmd_plugins(const Options& o, std::ostream& out, std::ostream& err);
int cmd_describe(const Options& o, std::ostream& out, std::ostream& err);

int main_entry(int argc, char** argv, std::ostream& out, std::ostream& err);

// The whole of `text` as a number in [lo, hi]; std::invalid_argument naming `option` otherwise.
double parse_number(const std::string& option, const std::string& text, double lo, double hi);

}  // namespace onestack::cli
