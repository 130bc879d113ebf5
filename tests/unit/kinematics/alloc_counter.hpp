#pragma once
// Counts heap allocations made by the code under test, so "no allocation per call" is checked,
// not just claimed. Include from exactly one .cpp per test binary, and link that binary with
// -Wl,--wrap=malloc: Eigen allocates through std::malloc (caught by the wrap in every statically
// linked object), std containers through operator new (caught by the replacement below).
#include <cstddef>
#include <cstdlib>
#include <new>

namespace servoflow_test {
// volatile: the compiler treats malloc as a builtin that touches no globals and would otherwise
// fold the counter reads across the (wrapped) calls.
inline volatile long g_allocations = 0;
inline volatile bool g_counting = false;
struct AllocationCounter {
  AllocationCounter() { g_allocations = 0; g_counting = true; }
  ~AllocationCounter() { g_counting = false; }
  long count() const { return g_allocations; }
};
}  // namespace servoflow_test

extern "C" void* __real_malloc(std::size_t size);
extern "C" void* __wrap_malloc(std::size_t size) {
  if (servoflow_test::g_counting) servoflow_test::g_allocations = servoflow_test::g_allocations + 1;
  return __real_malloc(size);
}

void* operator new(std::size_t size) {
  if (servoflow_test::g_counting) servoflow_test::g_allocations = servoflow_test::g_allocations + 1;
  if (void* p = __real_malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
// GCC 12 cannot see that the replaced operator new above mallocs, and warns that these frees
// mismatch it where both are inlined into one caller.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
