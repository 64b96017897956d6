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

// Every call of a top over items 0 .. n - 1 as call_run_end cuts them: visit(first, end) once per call, in
// order. Host-side helper of the cycle model, which prices the calls the host makes.
template <class Visit>
inline void for_each_call_run(int n, const int ptr[], int max_items, int max_entries, Visit visit) {
CallRuns:
  for (int first = 0; first < n;) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=4096
    const int end = call_run_end(first, n, ptr, max_items, max_entries);
    visit(first, end);
    first = end;
  }
}

// The camera-side packed tops' size check, before anything is written: the call's m counts read one per
// clock into the on-chip copy counts[]. True when none is negative and they sum to at most MaxTotal.
template <int MaxItems, long MaxTotal>
inline bool load_call_counts(const int* count, int m, int counts[MaxItems]) {
  long total = 0;
CallCountsLoad:
  for (int j = 0; j < m; ++j) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxItems
#pragma HLS PIPELINE II=1
    const int c = count[j];
    counts[j] = c;
    total += c < 0 ? MaxTotal + 1 : c;
  }
  return total <= MaxTotal;
}

// The point-group tops' size check (point_blocks_packed, back_sub_packed): load_call_counts's, and on the
// way each group of Lanes consecutive points' longest count (group_trips[g / Lanes], at least 1: the trips
// per lane of its group) and the call's trips, Lanes x their sum.
template <int MaxItems, long MaxTotal, int Lanes>
inline bool load_point_group_counts(const int* count, int n, int counts[MaxItems],
                                    int group_trips[(MaxItems + Lanes - 1) / Lanes], long& trips) {
  long total = 0;
  int longest = 1, lane = 0;
  trips = 0;
PointGroupCountsLoad:
  for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=1 max=MaxItems
#pragma HLS PIPELINE II=1
    const int c = count[i];
    counts[i] = c;
    total += c < 0 ? MaxTotal + 1 : c;
    longest = c > longest ? c : longest;
    if (lane == Lanes - 1 || i == n - 1) {
      group_trips[i / Lanes] = longest;
      trips += static_cast<long>(Lanes) * longest;
      longest = 1;
      lane = 0;
    } else {
      ++lane;
    }
  }
  return total <= MaxTotal;
}

}  // namespace sba
}  // namespace lmhls
