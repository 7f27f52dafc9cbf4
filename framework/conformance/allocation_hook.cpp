#include "conformance/allocation_hook.hpp"

#include <dlfcn.h>

#include <atomic>
#include <cerrno>
#include <cstddef>

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};

inline void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// glibc lets an executable replace the malloc family; each replacement counts and forwards.
#define POIS_EXPORTED __attribute__((visibility("default")))
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

POIS_EXPORTED void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
POIS_EXPORTED void* calloc(std::size_t n, std::size_t m) {
  count();
  return __libc_calloc(n, m);
}
POIS_EXPORTED void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
POIS_EXPORTED void* memalign(std::size_t a, std::size_t n) {
  count();
  return __libc_memalign(a, n);
}
POIS_EXPORTED void* aligned_alloc(std::size_t a, std::size_t n) {
  count();
  return __libc_memalign(a, n);
}
POIS_EXPORTED int posix_memalign(void** out, std::size_t a, std::size_t n) {
  count();
  void* p = __libc_memalign(a, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
POIS_EXPORTED void free(void* p) {
  __libc_free(p);
}
}

namespace pois::conformance {

namespace {
void start() {
  allocations.store(0, std::memory_order_relaxed);
  counting.store(true, std::memory_order_seq_cst);
}
long stop() {
  counting.store(false, std::memory_order_seq_cst);
  return allocations.load(std::memory_order_relaxed);
}
// What a library's reference to malloc binds to: ours, unless the executable failed to
// export it (then plugins would allocate uncounted).
bool interposed() {
  void* bound = dlsym(RTLD_DEFAULT, "malloc");
  return bound == reinterpret_cast<void*>(&malloc);
}
}  // namespace

AllocationCounter interposed_allocation_counter() {
  return {&start, &stop, &interposed};
}

}  // namespace pois::conformance
