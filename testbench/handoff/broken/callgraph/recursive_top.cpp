// Broken on purpose: the top reaches a recursive template (sum over a binary split).
template <class T>
T broken_tree_sum(const T* v, int n) {
  if (n == 1) return v[0];
  const int h = n / 2;
  return broken_tree_sum(v, h) + broken_tree_sum(v + h, n - h);
}

extern "C" float broken_recursive_top(const float v[64], int n) {
#pragma HLS INTERFACE mode=s_axilite port=return
  return broken_tree_sum(v, n < 1 ? 1 : (n > 64 ? 64 : n));
}
