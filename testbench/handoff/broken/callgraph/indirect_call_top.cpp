// Broken on purpose: the top calls through a function pointer (no fixed call graph, not synthesizable).
namespace {
float broken_twice(float x) { return 2.0f * x; }
float broken_square(float x) { return x * x; }
}  // namespace

extern "C" float broken_indirect_top(float x, int which) {
#pragma HLS INTERFACE mode=s_axilite port=return
  float (*op)(float) = which ? broken_twice : broken_square;
  return op(x);
}
