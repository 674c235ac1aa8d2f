#include "runtime/allocation_counter.hpp"

#include <atomic>
#include <cstddef>

// Counts heap allocations at the C level, so that both operator new and Eigen's own allocator
// (which calls malloc directly) are seen. glibc supports replacing malloc this way. Under
// AddressSanitizer the sanitizer owns malloc: the hook is compiled out and the counting tests are
// skipped there (the plain build runs them).
#if defined(__SANITIZE_ADDRESS__) || defined(AFC_UNDER_ADDRESS_SANITIZER)
namespace {
std::atomic<long> g_allocations{0};
}
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}
namespace {
std::atomic<long> g_allocations{0};
}
extern "C" void* malloc(std::size_t size) {
  ++g_allocations;
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  ++g_allocations;
  return __libc_realloc(p, size);
}
extern "C" void free(void* p) {
  __libc_free(p);
}
#endif

long afc::test::allocations() {
  return g_allocations.load();
}
