// Counting heap allocations for the block harness: this object defines malloc and its relatives
// in the test executable, which interposes them for every library of the process (plugins
// loaded later included, and operator new, which libstdc++ implements with malloc). Each one
// counts when the calling thread has a Scope open, then forwards to glibc's allocator (its
// __libc_* entry points), so memory is still freed by glibc's free.

#include <cerrno>
#include <cstddef>

#include "servoflow/testing/block_harness.hpp"

extern "C" {
void* __libc_malloc(std::size_t size) noexcept;
void* __libc_calloc(std::size_t n, std::size_t size) noexcept;
void* __libc_realloc(void* p, std::size_t size) noexcept;
void* __libc_memalign(std::size_t alignment, std::size_t size) noexcept;
}

namespace {

// Plain integers: a thread's own counter needs no synchronisation, and TLS of the executable is
// set up before any code runs, so malloc may use it from the first call on.
__attribute__((tls_model("initial-exec"))) thread_local long t_allocations = 0;
__attribute__((tls_model("initial-exec"))) thread_local int t_scopes = 0;

inline void count() {
  if (t_scopes > 0) ++t_allocations;
}

}  // namespace

extern "C" {

void* malloc(std::size_t size) noexcept {
  count();
  return __libc_malloc(size);
}

void* calloc(std::size_t n, std::size_t size) noexcept {
  count();
  return __libc_calloc(n, size);
}

void* realloc(void* p, std::size_t size) noexcept {
  count();
  return __libc_realloc(p, size);
}

void* memalign(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}

void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}

int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  count();
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr && size != 0) return ENOMEM;
  *out = p;
  return 0;
}

}  // extern "C"

namespace servoflow::testing {

AllocationCounter::Scope::Scope() : start_(t_allocations) { ++t_scopes; }
AllocationCounter::Scope::~Scope() { --t_scopes; }
long AllocationCounter::Scope::count() const { return t_allocations - start_; }

}  // namespace servoflow::testing
