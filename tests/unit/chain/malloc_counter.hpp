#pragma once
// Counts heap allocations, including those inside shared libraries: the chain components call
// Orocos KDL (liborocos-kdl.so), whose calls to malloc a link-time --wrap cannot see. This
// header defines malloc, calloc and realloc themselves, so the dynamic linker binds every
// library's calls to them (operator new in libstdc++ goes through malloc too); they count and
// forward to glibc's allocator. Include from exactly one .cpp of the test binary.
#include <cstddef>

extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t n, std::size_t size);
extern "C" void* __libc_realloc(void* p, std::size_t size);

namespace servoflow_test {
// volatile: the compiler knows malloc's semantics and could otherwise fold the counter reads.
inline volatile long g_mallocs = 0;
inline volatile bool g_counting_mallocs = false;
struct MallocCounter {
  MallocCounter() {
    g_mallocs = 0;
    g_counting_mallocs = true;
  }
  ~MallocCounter() { g_counting_mallocs = false; }
  long count() const { return g_mallocs; }
};
inline void count_one() {
  if (g_counting_mallocs) g_mallocs = g_mallocs + 1;
}
}  // namespace servoflow_test

extern "C" void* malloc(std::size_t size) {
  servoflow_test::count_one();
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  servoflow_test::count_one();
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  servoflow_test::count_one();
  return __libc_realloc(p, size);
}
