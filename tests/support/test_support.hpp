#pragma once
// Helpers for tests: where things are, running the onestack binary, loading plugins.
#include <array>
#include <cstdio>
#include <filesystem>
#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include "onestack/runtime/pipeline.hpp"
#include "onestack/runtime/plugin_loader.hpp"

namespace onestack::test {

inline std::filesystem::path source_dir() { return ONESTACK_SOURCE_DIR; }
inline std::filesystem::path plugin_dir() { return ONESTACK_PLUGIN_DIR; }
inline std::filesystem::path bad_plugin_dir() { return ONESTACK_BAD_PLUGIN_DIR; }
inline std::filesystem::path shared_data_dir() { return source_dir() / ".." / "shared" / "data"; }

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout; stderr goes to `err`
  std::string err;
};

// Runs a shell command line, capturing stdout and stderr.
inline CommandResult run_shell(const std::string& command) {
  CommandResult r;
  const auto err_file = std::filesystem::temp_directory_path() / ("onestack_test_err_" + std::to_string(::getpid()));
  const std::string cmd = command + " 2>\"" + err_file.string() + "\"";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (FILE* e = fopen(err_file.c_str(), "r")) {
    while ((n = fread(buf.data(), 1, buf.size(), e)) > 0) r.err.append(buf.data(), n);
    fclose(e);
  }
  std::filesystem::remove(err_file);
  return r;
}

// Runs the onestack binary with `args` (a shell-quoted string).
inline CommandResult run_onestack(const std::string& args) {
  return run_shell(std::string("\"") + ONESTACK_BINARY + "\" " + args);
}

// A whole file as text ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& f) {
  std::ifstream in(f);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

// A shipped pipeline's text with its configs-relative paths (": ../", ": maps/",
// ": scenarios/") made absolute, so that a copy written elsewhere still runs.
inline std::string with_absolute_config_paths(std::string text) {
  const std::string configs = (source_dir() / "configs").string() + "/";
  for (const char* rel : {"../", "maps/", "scenarios/"}) {
    const std::string from = std::string(": ") + rel, to = ": " + configs + rel;
    for (std::size_t k = text.find(from); k != std::string::npos; k = text.find(from, k + to.size())) text.replace(k, from.size(), to);
  }
  return text;
}

// Writes a shipped pipeline's (edited) text to `file` with its paths made absolute
// (with_absolute_config_paths), creating the folder; returns `file`.
inline std::filesystem::path write_pipeline_copy(const std::string& text, const std::filesystem::path& file) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << with_absolute_config_paths(text);
  return file;
}

// Replaces the first `from` in `text` by `to`; false if `from` is not there.
inline bool replace_first(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) return false;
  text.replace(at, from.size(), to);
  return true;
}

// The guard chain of docs/guards.md in place of a shipped pipeline's one guard line:
// input -> driving area -> dynamic limits -> collision. False if the line is not there.
inline bool with_guard_chain(std::string& text) {
  const std::string v = "params: {vehicle: ../vehicles/cocar.yaml}";
  return replace_first(text, "  - {name: guard, component: collision_guard, " + v + "}\n",
                       "  - {name: input_guard, component: input_guard, " + v + ", remap: {guards/trajectory: guards/inputs}}\n"
                       "  - {name: area_guard, component: area_guard, " + v +
                           ", remap: {planning/trajectory: guards/inputs, guards/trajectory: guards/area}}\n"
                           "  - {name: limits_guard, component: limits_guard, " + v +
                           ", remap: {planning/trajectory: guards/area, guards/trajectory: guards/limits}}\n"
                           "  - {name: guard, component: collision_guard, " + v + ", remap: {planning/trajectory: guards/limits}}\n");
}

// `onestack run PIPELINE --duration S` in a child process, its stderr into `log`; the pid.
inline pid_t spawn_run(const std::filesystem::path& pipeline, const std::filesystem::path& log, int duration_s) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stderr);
    std::freopen("/dev/null", "w", stdout);
    const std::string file = pipeline.string(), duration = std::to_string(duration_s);
    execl(ONESTACK_BINARY, ONESTACK_BINARY, "run", file.c_str(), "--duration", duration.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Polls `log` every 100 ms, `tries` times, until `re` matches: the match's groups (empty when
// it never did).
inline std::vector<std::string> wait_for_log(const std::filesystem::path& log, const std::regex& re, int tries) {
  for (int i = 0; i < tries; ++i) {
    std::smatch m;
    const std::string text = read_text(log);
    if (std::regex_search(text, m, re)) return std::vector<std::string>(m.begin(), m.end());
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return {};
}

inline void load_project_plugins(runtime::PluginRegistry& reg) { reg.scan({plugin_dir()}); }

}  // namespace onestack::test
