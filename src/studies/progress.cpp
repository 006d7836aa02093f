#include "rkse/studies/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace rkse::studies {

Progress::Progress(std::string label, std::int64_t total, bool quiet)
    : label_(std::move(label)), total_(total > 0 ? total : 1), enabled_(!quiet && ::isatty(2)),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

Progress::~Progress() {
  if (enabled_) draw(true);
}

void Progress::tick(std::int64_t n) {
  done_ += n;
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mu_);
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(200) && done_ < total_) return;
  last_draw_ = now;
  draw(false);
}

void Progress::draw(bool final) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::int64_t done = done_ < total_ ? done_.load() : total_;
  const double frac = static_cast<double>(done) / static_cast<double>(total_);
  const double remaining = frac > 0 ? elapsed * (1 - frac) / frac : 0;
  const int width = 30, filled = static_cast<int>(frac * width);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(width, '.');
  std::fprintf(stderr, "\r%-14s [%s] %3d%%  %6.1f s elapsed, %6.1f s left", label_.c_str(), bar.c_str(),
               static_cast<int>(frac * 100), elapsed, remaining);
  if (final) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace rkse::studies
