// Runs the heap-allocating fixture top through the same harness pieces as the real hand-off testbenches;
// the zero-allocation check must fail (ctest asserts the FAIL line and the non-zero exit).
#include "testbench/handoff/broken/heap/heap_top.hpp"
#include "testbench/handoff/handoff_common.hpp"

int main() {
  lmhls::handoff::Verdict verdict("broken_heap_top");
  static float v[kBrokenHeapMax];
  for (int i = 0; i < kBrokenHeapMax; ++i) v[i] = static_cast<float>(i);
  float s = 0;
  bool counted = false;
  const std::size_t allocations = lmhls::handoff::allocations_during([&] { s = broken_heap_top(v, 10); }, counted);
  verdict.check(s == 45.0f, "sum of 0..9", lmhls::handoff::fmt("got %g", s));
  if (!counted) verdict.check(false, "allocation counting compiled in", "LMHLS_COUNT_ALLOCATIONS unset");
  lmhls::handoff::check_no_heap(verdict, allocations, counted);
  return verdict.exit_code();
}
