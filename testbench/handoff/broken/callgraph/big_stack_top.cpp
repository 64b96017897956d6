// Broken on purpose: two nested calls whose frames are each below the bound used by its test (64 KiB)
// but whose sum along the call path is above it (2 x 40 KiB), so only the path check catches it.
namespace {
float broken_inner(const float* v) {
  float local[10240];
Fill:
  for (int i = 0; i < 10240; ++i) local[i] = v[i % 64];
  return local[10239];
}
float broken_outer(const float* v) {
  float local[10240];
Fill:
  for (int i = 0; i < 10240; ++i) local[i] = v[i % 64];
  return local[0] + broken_inner(v);
}
}  // namespace

extern "C" float broken_big_stack_top(const float v[64]) {
#pragma HLS INTERFACE mode=s_axilite port=return
  return broken_outer(v);
}
