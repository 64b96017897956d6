// Broken on purpose: the outer loop is runtime-bound; its only LOOP_TRIPCOUNT sits in the inner loop,
// which does not count for the outer one.
#pragma once
template <class T, int MaxRows, int MaxCols>
inline void broken_scale(T m[MaxRows][MaxCols], int rows, int cols, T s) {
ScaleRows:
  for (int r = 0; r < rows; ++r) {
  ScaleCols:
    for (int c = 0; c < cols; ++c) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxCols
      m[r][c] *= s;
    }
  }
}
