// Calls the out-of-bounds fixture top with a full-depth array, as the real testbenches do; only the
// sanitizer build can notice the read past its end.
#include <cstdio>

#include "testbench/handoff/broken/sanitize/oob_top.hpp"

static float v[kBrokenOobMax];

int main() {
  for (int i = 0; i < kBrokenOobMax; ++i) v[i] = 1.0f;
  const float s = broken_oob_top(v, kBrokenOobMax);
  std::printf("broken_oob_top: sum %g\n", static_cast<double>(s));
  return 0;
}
