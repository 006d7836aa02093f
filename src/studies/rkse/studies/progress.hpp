// A progress bar on stderr with elapsed and remaining time; silent when quiet or when stderr is
// not a terminal. Thread-safe: tick() may be called from worker threads.
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace rkse::studies {

class Progress {
 public:
  Progress(std::string label, std::int64_t total, bool quiet);
  ~Progress();
  void tick(std::int64_t n = 1);

 private:
  void draw(bool final);
  std::string label_;
  std::int64_t total_;
  std::atomic<std::int64_t> done_{0};
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  std::mutex mu_;
};

}  // namespace rkse::studies
