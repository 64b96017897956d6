// Fixture kernel for the port-demand reject tests (testbench/handoff/broken/ports/README.md): the shape of
// an S-tile loop that reads a term's 27 + 27 scalars per trip.
#pragma once

template <int TermII>
inline float fixture_terms(int n, const float* y, const float* w) {
  float acc = 0.0f;
FixtureTerms:
  for (int t = 0; t < n; ++t) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=64
#pragma HLS PIPELINE II=TermII
  FixtureCells:
    for (int e = 0; e < 27; ++e) {
#pragma HLS UNROLL
      acc += y[27 * t + e] * w[27 * t + e];
    }
  }
  return acc;
}
