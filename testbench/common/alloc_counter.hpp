// Counts heap allocations made by this process, and their bytes, to prove that a kernel call allocates
// nothing and that a parser fed a lying header allocates little.
//
// Every testbench links alloc_counter.cpp. In a normal build it replaces operator new/delete and the
// malloc family (forwarding to glibc's __libc_malloc). Under AddressSanitizer those replacements would
// bypass ASan's allocator (and ASan would then report every free as invalid), so instead the counter
// registers ASan's own allocation hook (__sanitizer_install_malloc_and_free_hooks), which ASan calls for
// every allocation it serves: malloc, calloc, realloc and operator new alike. Both ways count the same
// events. Usage:
//   lmhls::test::AllocationScope scope;   // starts counting
//   kernel(...);
//   EXPECT_EQ(scope.count(), 0);
//   EXPECT_LT(scope.bytes(), 1 << 20);
#pragma once

#include <cstddef>

namespace lmhls::test {

// Allocations (operator new of any form, malloc, calloc, realloc) since the process started.
std::size_t allocation_count();
// Bytes requested by those allocations (realloc counts its new size), since the process started.
std::size_t allocated_bytes();
// True when the counter runs on ASan's hook rather than on replaced allocation functions.
bool counting_through_sanitizer();

class AllocationScope {
 public:
  AllocationScope() : start_(allocation_count()), start_bytes_(allocated_bytes()) {}
  std::size_t count() const { return allocation_count() - start_; }
  std::size_t bytes() const { return allocated_bytes() - start_bytes_; }

 private:
  std::size_t start_, start_bytes_;
};

}  // namespace lmhls::test
