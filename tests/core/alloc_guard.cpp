// Counts heap allocations in the test binary, so that tests can assert the real-time step never
// allocates (Drake's LimitMalloc idea, in a small form).
#include "alloc_guard.hpp"

#include <cstdlib>
#include <new>

namespace rkse::test {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  rkse::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
