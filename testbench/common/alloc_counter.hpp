// Counts heap allocations made by this process, to prove that a kernel call allocates nothing.
//
// The counting replacements of operator new/delete and malloc-family hooks live in alloc_counter.cpp,
// which every testbench links. Usage:
//   lmhls::test::AllocationScope scope;   // starts counting
//   kernel(...);
//   EXPECT_EQ(scope.count(), 0);
#pragma once

#include <cstddef>

namespace lmhls::test {

// Allocations (operator new of any form, malloc, calloc, realloc) since the process started.
std::size_t allocation_count();

class AllocationScope {
 public:
  AllocationScope() : start_(allocation_count()) {}
  std::size_t count() const { return allocation_count() - start_; }

 private:
  std::size_t start_;
};

}  // namespace lmhls::test
