#include "testbench/common/alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define LMHLS_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LMHLS_ASAN 1
#endif
#endif

namespace {
std::atomic<std::size_t> g_allocations{0};
std::atomic<std::size_t> g_bytes{0};

void record(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  g_bytes.fetch_add(size, std::memory_order_relaxed);
}
}  // namespace

namespace lmhls::test {
std::size_t allocation_count() { return g_allocations.load(std::memory_order_relaxed); }
std::size_t allocated_bytes() { return g_bytes.load(std::memory_order_relaxed); }
#ifdef LMHLS_ASAN
bool counting_through_sanitizer() { return true; }
#else
bool counting_through_sanitizer() { return false; }
#endif
}  // namespace lmhls::test

#ifdef LMHLS_ASAN
// ASan serves every allocation (operator new included) from its own allocator and calls this hook with
// the requested size. Installed before main by a static initialiser.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void*, std::size_t size) { record(size); }
void on_free(const volatile void*) {}
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
}

// operator new in all its forms funnels through these two.
void* operator new(std::size_t size) {
  record(size);
  if (void* p = __libc_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  record(size);
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void* operator new(std::size_t size, std::align_val_t align) {
  record(size);
  if (void* p = std::aligned_alloc(static_cast<std::size_t>(align), (size + static_cast<std::size_t>(align) - 1) /
                                                                          static_cast<std::size_t>(align) *
                                                                          static_cast<std::size_t>(align)))
    return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) { return operator new(size, align); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

// malloc-family calls made directly (C code, Eigen's aligned_malloc) are counted through glibc's public
// entry points, forwarding to glibc's own implementation (__libc_malloc and friends). glibc's
// aligned_alloc does not go through malloc, so operator new(align_val_t) records its size itself above.
extern "C" {
void* malloc(std::size_t size) {
  record(size);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  record(n * size);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  record(size);
  return __libc_realloc(p, size);
}
}
#endif
