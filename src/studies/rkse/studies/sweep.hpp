// The one job runner of the studies: a fixed list of jobs (scenario, seed, reading, ...), run on
// all cores, each result stored at its job's index, so that what a study computes from them does
// not depend on the thread count or the order the jobs finish in (tested). One progress display.
#pragma once
#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rkse/studies/progress.hpp"

namespace rkse::studies {

struct RunOptions {
  unsigned threads = 0;  // 0: every core
  bool quiet = false;    // no progress display
};

/// Threads the runner uses for n jobs.
inline unsigned worker_count(const RunOptions& o, std::size_t n) {
  unsigned t = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(t, n)));
}

/// Runs f(i) for every i in [0, n) on the runner's threads and returns the results in index order.
/// f must be safe to call concurrently for different i. The first exception in index order is
/// rethrown as std::runtime_error with its message once every job has finished.
template <class F>
auto run_jobs(std::size_t n, const RunOptions& o, const std::string& label, F&& f) -> std::vector<decltype(f(std::size_t{0}))> {
  using R = decltype(f(std::size_t{0}));
  std::vector<R> out(n);
  std::vector<std::string> errors(n);
  std::atomic<std::size_t> next{0};
  Progress bar(label, static_cast<std::int64_t>(n), o.quiet);
  auto worker = [&] {
    for (std::size_t j = next++; j < n; j = next++) {
      try {
        out[j] = f(j);
      } catch (const std::exception& e) {
        errors[j] = e.what();
      }
      bar.tick();
    }
  };
  const unsigned t = worker_count(o, n);
  std::vector<std::thread> pool;
  for (unsigned i = 1; i < t; ++i) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  for (const std::string& e : errors)
    if (!e.empty()) throw std::runtime_error(e);
  return out;
}

}  // namespace rkse::studies
