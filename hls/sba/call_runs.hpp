// How a problem is cut into calls of a shipped top whose call holds at most a given number of items
// (points, cameras) and of their entries (terms, observations): runs of consecutive items of a CSR pointer
// array, each run as long as both limits allow. The host's device layer cuts by it and the cycle model
// prices the same calls, so the two cannot disagree on where a call ends.
#pragma once

namespace lmhls {
namespace sba {

// The camera runs of the camera-side tops (the camera blocks, hls/tops/sba_camblocks_*, the Y blocks,
// sba_yblocks_*, and the right-hand side, sba_erhs_*): at most this many cameras and observations per call (their MaxCameras and MaxObs
// in hls/tops/shipped_tops.txt, static_assert-ed by the tops), so both cut a problem into the same calls.
constexpr int kCameraRunCameras = 4096;
constexpr int kCameraRunObs = 262144;

// The point runs of the point-side tops (the point blocks, hls/tops/sba_ptblocks_*, and the back
// substitution, sba_backsub_*): at most this many points and terms (observations) per call, their MaxPoints
// and MaxTerms, static_assert-ed by the tops.
constexpr int kPointRunPoints = 4096;
constexpr int kPointRunTerms = 65536;

// The end of the run that starts at item `first` of items 0 .. n - 1, item i owning entries ptr[i] ..
// ptr[i + 1] - 1: items are taken in order while the run holds at most max_items items and max_entries
// entries, and at least one item (an item of more than max_entries entries makes a run of its own, which
// the top refuses). Host-side helper.
inline int call_run_end(int first, int n, const int ptr[], int max_items, int max_entries) {
  int end = first + 1;
CallRunItems:
  while (end < n && end - first < max_items && ptr[end + 1] - ptr[first] <= max_entries) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=4096
    ++end;
  }
  return end;
}

}  // namespace sba
}  // namespace lmhls
