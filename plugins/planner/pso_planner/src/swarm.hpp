#pragma once
// Particle swarm optimisation (Kennedy & Eberhart 1995, with Clerc & Kennedy's 2002
// constriction coefficients as defaults) over a box, and the fork-join pool it evaluates
// particles on. Random numbers are a counter-based hash of (seed, cycle, particle,
// iteration, dimension), evaluation is per particle and the reduction is serial in particle
// order: the result does not depend on the number of threads.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

namespace onestack::pso {

inline std::uint64_t mix64(std::uint64_t x) {  // splitmix64's finaliser
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
// Uniform in [0, 1) from a key.
inline double uniform(std::uint64_t key) { return static_cast<double>(mix64(key) >> 11) * 0x1.0p-53; }
inline std::uint64_t key(std::uint64_t seed, std::uint64_t cycle, std::uint64_t particle, std::uint64_t iteration,
                         std::uint64_t dim) {
  return mix64(mix64(mix64(mix64(seed ^ (cycle * 0x100000001b3ull)) ^ particle) ^ iteration) ^ dim);
}

// Runs f(0..n-1) on the calling thread and `threads - 1` workers; returns when all are done.
class WorkPool {
 public:
  explicit WorkPool(std::size_t threads) {
    for (std::size_t i = 1; i < std::max<std::size_t>(1, threads); ++i) workers_.emplace_back([this] { work(); });
  }
  ~WorkPool() {
    {
      std::lock_guard lock(mu_);
      quit_ = true;
    }
    cv_.notify_all();
    for (auto& t : workers_) t.join();
  }
  WorkPool(const WorkPool&) = delete;
  WorkPool& operator=(const WorkPool&) = delete;
  std::size_t threads() const { return workers_.size() + 1; }

  template <class F>
  void run(std::size_t n, F& f) {
    if (workers_.empty() || n < 2) {
      for (std::size_t i = 0; i < n; ++i) f(i);
      return;
    }
    const auto call = [](void* p, std::size_t i) { (*static_cast<F*>(p))(i); };
    {
      std::lock_guard lock(mu_);
      job_ = &f;
      call_ = call;
      n_ = n;
      next_.store(0);
      done_ = 0;
      ++generation_;
    }
    cv_.notify_all();
    const std::size_t mine = drain(&f, call, n);
    std::unique_lock lock(mu_);
    done_ += mine;
    // Every item done and every worker that joined this round out of it: no late worker can
    // touch the next round's counter.
    finished_.wait(lock, [&] { return done_ == n_ && active_ == 0; });
    job_ = nullptr;
  }

 private:
  std::size_t drain(void* job, void (*call)(void*, std::size_t), std::size_t n) {
    std::size_t count = 0;
    for (std::size_t i; (i = next_.fetch_add(1)) < n; ++count) call(job, i);
    return count;
  }
  void work() {
    std::uint64_t seen = 0;
    std::unique_lock lock(mu_);
    for (;;) {
      cv_.wait(lock, [&] { return quit_ || (generation_ != seen && job_); });
      if (quit_) return;
      seen = generation_;
      void* job = job_;
      auto* call = call_;
      const std::size_t n = n_;
      ++active_;
      lock.unlock();
      const std::size_t mine = drain(job, call, n);
      lock.lock();
      done_ += mine;
      --active_;
      if (done_ == n_ && active_ == 0) finished_.notify_one();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex mu_;
  std::condition_variable cv_, finished_;
  void* job_ = nullptr;
  void (*call_)(void*, std::size_t) = nullptr;
  std::size_t n_ = 0, done_ = 0, active_ = 0;
  std::atomic<std::size_t> next_{0};
  std::uint64_t generation_ = 0;
  bool quit_ = false;
};

struct SwarmParams {
  std::size_t particles = 40;
  std::size_t iterations = 20;
  std::size_t stagnation = 6;      // stop after this many iterations without a better g (0 = never)
  double inertia = 0.7298;         // Clerc & Kennedy's constriction, as inertia form
  double cognitive = 1.49618, social = 1.49618;
  double velocity_clamp = 0.2;     // of the box width per dimension
  std::uint64_t seed = 1;
};

// A swarm over dimension `dims` with box bounds. `eval(particle, x)` returns the cost of
// the position x (it may move x, a repair; the planner does not); it is called
// concurrently for different particles. `improved(particle)` is called serially when that
// particle became the global best.
class Swarm {
 public:
  void reset(std::size_t particles, std::size_t dims) {
    n_ = particles, d_ = dims;
    for (auto* v : {&x_, &u_, &pbest_}) v->assign(n_ * d_, 0.0);
    pcost_.assign(n_, std::numeric_limits<double>::infinity());
    cost_.assign(n_, 0.0);
    g_.assign(d_, 0.0);
    history_.clear();
    history_.reserve(64);
  }
  double* position(std::size_t i) { return &x_[i * d_]; }
  const double* best() const { return g_.data(); }
  double best_cost() const { return gcost_; }
  std::size_t best_particle() const { return gbest_; }
  std::size_t iterations_run() const { return iters_; }
  bool deadline_hit() const { return deadline_hit_; }
  const std::vector<double>& history() const { return history_; }  // g's cost after each iteration (0 = initial)

  // Positions must be set (position(i)) before the call; velocities start at zero.
  template <class Eval, class Improved>
  void run(const SwarmParams& p, const double* lo, const double* hi, std::uint64_t cycle, WorkPool& pool, Eval& eval,
           Improved& improved,
           std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max()) {
    std::fill(u_.begin(), u_.end(), 0.0);
    gcost_ = std::numeric_limits<double>::infinity();
    gbest_ = 0;
    auto evaluate = [&](std::size_t i) {
      double* x = position(i);
      for (std::size_t k = 0; k < d_; ++k) x[k] = std::clamp(x[k], lo[k], hi[k]);
      cost_[i] = eval(i, x);
    };
    const auto reduce = [&]() {
      bool better = false;
      for (std::size_t i = 0; i < n_; ++i) {
        if (cost_[i] < pcost_[i]) pcost_[i] = cost_[i], std::copy_n(position(i), d_, &pbest_[i * d_]);
        if (cost_[i] < gcost_) {
          gcost_ = cost_[i], gbest_ = i, better = true;
          std::copy_n(position(i), d_, g_.data());
          improved(i);
        }
      }
      history_.push_back(gcost_);
      return better;
    };
    std::fill(pcost_.begin(), pcost_.end(), std::numeric_limits<double>::infinity());
    pool.run(n_, evaluate);
    reduce();
    std::size_t still = 0;
    iters_ = 0;
    deadline_hit_ = false;
    auto move = [&](std::size_t i) {
      double* x = position(i);
      double* u = &u_[i * d_];
      const double* pb = &pbest_[i * d_];
      for (std::size_t k = 0; k < d_; ++k) {
        const double r1 = uniform(key(p.seed, cycle, i, iters_, 2 * k)), r2 = uniform(key(p.seed, cycle, i, iters_, 2 * k + 1));
        const double vmax = p.velocity_clamp * (hi[k] - lo[k]);
        u[k] = std::clamp(p.inertia * u[k] + p.cognitive * r1 * (pb[k] - x[k]) + p.social * r2 * (g_[k] - x[k]), -vmax, vmax);
        x[k] += u[k];
        if (x[k] < lo[k] || x[k] > hi[k]) x[k] = std::clamp(x[k], lo[k], hi[k]), u[k] = 0;
      }
      cost_[i] = eval(i, x);
    };
    for (iters_ = 1; iters_ <= p.iterations; ++iters_) {
      if (std::chrono::steady_clock::now() >= deadline) {
        deadline_hit_ = true;
        break;
      }
      pool.run(n_, move);
      still = reduce() ? 0 : still + 1;
      if (p.stagnation && still >= p.stagnation) {
        ++iters_;
        break;
      }
    }
    --iters_;
  }

 private:
  std::size_t n_ = 0, d_ = 0, gbest_ = 0, iters_ = 0;
  std::vector<double> x_, u_, pbest_, pcost_, cost_, g_, history_;
  double gcost_ = std::numeric_limits<double>::infinity();
  bool deadline_hit_ = false;
};

}  // namespace onestack::pso
