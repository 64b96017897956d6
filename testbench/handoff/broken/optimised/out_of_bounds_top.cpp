// Broken on purpose: the copy loop runs one element past a 9-word local array (an off-by-one that only
// the optimiser's value-range analysis sees: -Warray-bounds / -Waggressive-loop-optimizations at -O2).
extern "C" float broken_bounds_top(const float in[9]) {
#pragma HLS INTERFACE mode=s_axilite port=return
  float local[9];
  float s = 0.0f;
CopyIn:
  for (int i = 0; i <= 9; ++i) {
    local[i] = in[i];
    s += local[i];
  }
  return s;
}
