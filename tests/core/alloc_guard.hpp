#pragma once
#include <atomic>
namespace rkse::test {
extern std::atomic<long> g_allocations;
/// Number of heap allocations made while `f` runs.
template <class F>
long allocations_during(F&& f) {
  const long before = g_allocations.load();
  f();
  return g_allocations.load() - before;
}
}  // namespace rkse::test
