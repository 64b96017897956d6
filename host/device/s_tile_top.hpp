// The S-tile engine (Algorithm 1, line 10) through a shipped top: the host side of hls/tops/sba_stile_*.
//
// A top holds at most MaxCameras U tiles (it damps them into U*: line 6 for the cameras), MaxObs Y and W blocks, MaxPairs pairs and MaxTerms terms; a
// bundle-adjustment problem of thousands of cameras needs many calls. Tiles are independent (S_jk needs
// U*_j, camera j's Y blocks and the W blocks of the terms of (j, k)), so the pair list is cut into runs of
// consecutive pairs, each run renumbered into the top's index space:
//   - its rows (the distinct j, ascending) become local cameras 0 .. R-1, R < MaxCameras; a diagonal pair
//     keeps k = j, an off-diagonal one gets the local id R (the engine reads k only to tell a diagonal
//     tile and to check j <= k < m), so m = R + 1;
//   - each row's Y blocks are copied once, consecutively (the row's y_begin is local);
//   - each W block its terms name is copied once (first use gives its local index).
// A run grows pair by pair until one more pair would pass a maximum. A camera of more observations than
// MaxRowObs (the on-chip Y row buffer) is cut into chunks of at most MaxRowObs consecutive observations,
// each a local row of its own: its pairs' terms are split by the chunk their Y block falls in, so a pair
// becomes one record per chunk, S_jk = U*_jk - sum over chunks of the chunk's sum; the first chunk's row
// carries U_j (damp_u 1), a later chunk's a zero tile the engine leaves undamped (damp_u 0), and the host adds the records' tiles into S_jk. Rows are
// planned chunk by chunk (every pair of the row in chunk 0, then in chunk 1, ...), so a chunk's Y blocks
// are loaded once per call. The plan depends on the visibility only, so it is made once per problem;
// each LM step then packs, calls and unpacks.
#pragma once

#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/augment.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "host/device/backend.hpp"
#include "host/device/top_call.hpp"

namespace lmhls::device {

struct STileTop {
  const char* name;
  bool single_precision;
  int max_cameras, max_obs, max_pairs, max_terms, max_row_obs, term_ii;
};

const std::vector<STileTop>& shipped_s_tile_tops();
// The shipped S-tile top of this precision in the design of `part`; fails (ExitCode::kDeviceUnavailable) when none is listed.
const STileTop& s_tile_top_for(bool single_precision, Part part);

// The pair list of the whole problem (host/ba/visibility.hpp's arrays, CCS observation order).
struct STileLayout {
  int m;
  const std::vector<int>& cam_ptr;   // m + 1
  const std::vector<int>& pair_cam;  // 2 per pair, row by row
  const std::vector<int>& pair_ptr;  // pairs + 1
  const std::vector<int>& term_y;    // per term: observation (i, j)
  const std::vector<int>& term_w;    // per term: observation (i, k)
};

// One call: records in the top's index space, record q a part of pair pair_of[q] of the problem (all of
// it, unless its row camera has more observations than the row buffer holds).
struct STileCallPlan {
  int local_cameras = 0;
  std::vector<int> row_u;       // per local row r: the global camera whose U it carries, -1 for none
  std::vector<int> y_obs;       // global observation of local Y block b
  std::vector<int> w_obs;       // global observation of local W block b
  std::vector<int> pair_of;     // per record: its pair of the problem
  std::vector<sba::STilePair> pairs;
  std::vector<sba::STileTerm> terms;
};

// Cuts the pair list into calls of `top` (see above). Fails naming the camera or pair that no call holds.
std::vector<STileCallPlan> plan_s_tile_calls(const STileTop& top, const STileLayout& layout);
// The same calls with their records and W blocks but without their terms and Y blocks (empty): what a cost
// model needs, at a fraction of the memory.
std::vector<STileCallPlan> plan_s_tile_call_shapes(const STileTop& top, const STileLayout& layout);

// The S tiles of a whole problem on a shipped top, call after call.
template <class T>
class STileDevice {
 public:
  STileDevice(const DeviceOptions& options, const STileLayout& layout);

  // S (81 per pair, in pair order) from U (81 per camera, undamped: the top damps it by `damping`), Y and W
  // (27 per observation), flat as the host's kernels hold them.
  void run(const T* u, const sba::Damping<T>& damping, const T* y, const T* w, T* s);

  const STileTop& top() const { return top_; }
  int calls() const { return static_cast<int>(plan_.size()); }
  // Bytes one run (every call of one LM step) moves each way.
  TransferBytes bytes_per_run() const { return bytes_; }
  // Bytes the last run's calls moved each way (transfer_bytes of each call made): what the bytes_per_run
  // figures predict before any call (the Device* tests hold them equal).
  TransferBytes bytes_moved_last_run() const { return moved_; }
  // Bytes of the host's argument buffers: the largest call's, not the ports' depths.
  std::size_t host_buffer_bytes() const { return buffer_bytes(u_, y_, w_, s_, pairs_, terms_); }

 private:
  DeviceOptions options_;
  const STileTop& top_;
  std::vector<STileCallPlan> plan_;
  int num_pairs_;
  // Argument buffers at the plan's largest call, reused by every call.
  std::vector<AxiWord512<T>> u_, y_, w_, s_;
  std::vector<sba::STilePair> pairs_;
  std::vector<sba::STileTerm> terms_;
  TransferBytes bytes_;
  TransferBytes moved_;
};

}  // namespace lmhls::device
