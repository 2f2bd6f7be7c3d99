#pragma once
// Child processes for the cross-process tests (the stack, a tool, a broker) and waiting on
// them: a child is stopped on scope exit; every wait stretches by $ONESTACK_TEST_SLOWDOWN.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace onestack::test {

// A child process (the stack, or a tool kept running); killed on scope exit.
class Child {
 public:
  explicit Child(std::vector<std::string> args, const std::string& out_file = "/dev/null") {
    std::fflush(stdout);  // else the child would write the parent's unflushed output again
    pid_ = fork();
    if (pid_ == 0) {
      std::freopen(out_file.c_str(), "w", stdout);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
  }
  ~Child() {  // SIGTERM first: a clean exit frees the process's shared-memory segments
    if (pid_ <= 0 || reaped_) return;
    kill(pid_, SIGCONT);
    kill(pid_, SIGTERM);
    for (int i = 0; i < 150 && alive(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (alive()) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  void signal(int s) const { kill(pid_, s); }
  bool alive() {
    if (reaped_) return false;
    int st = 0;
    if (waitpid(pid_, &st, WNOHANG) == pid_) {
      reaped_ = true;
      status_ = st;
      return false;
    }
    return true;
  }
  // Exit code after SIGINT (or -1 if it had to be killed).
  int interrupt_and_wait(double timeout_s) {
    if (!alive()) return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
    kill(pid_, SIGINT);
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < until) {
      if (!alive()) return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return -1;
  }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
};

// Sanitizer builds run everything several times slower: $ONESTACK_TEST_SLOWDOWN stretches
// every wait (the tsan preset sets it).
inline double slowdown() {
  const char* s = std::getenv("ONESTACK_TEST_SLOWDOWN");
  const double f = s ? std::atof(s) : 1.0;
  return f >= 1.0 ? f : 1.0;
}

inline bool eventually(double timeout_s, const std::function<bool()>& f) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s * slowdown());
  while (std::chrono::steady_clock::now() < until) {
    if (f()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return false;
}

}  // namespace onestack::test
