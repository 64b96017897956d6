// The RFM LM core through a shipped top: the host side of hls/tops/rfm_lm_*.
//
// A top holds at most MaxMatches matches on chip and runs the whole LM over them, so a refinement is one
// call: the matches are packed into the 512-bit words of its m_axi port (pack_match_words, the function
// the tops' testbenches use), F_init, the settings and the results travel in its register map. A match set
// larger than the top's maximum cannot be cut into calls (every LM iteration needs every match); it is
// refused, naming the top and its maximum.
#pragma once

#include <vector>

#include "hls/rfm/rfm_types.hpp"
#include "host/device/backend.hpp"
#include "host/device/top_call.hpp"

namespace lmhls::device {

// A shipped RFM top (one row of hls/tops/shipped_tops.txt).
struct RfmTop {
  const char* name;       // extern "C" symbol, kernel name in an xclbin
  RfmArch arch;
  bool single_precision;  // float (true) or double
  int max_matches;
  int match_words;        // m_axi depth of its `matches` port, 512-bit words
  int match_ii;           // clocks per match of its loops over matches (kMatchII)
};

// Every shipped RFM top, in list order.
const std::vector<RfmTop>& shipped_rfm_tops();
// The shipped top of this architecture and precision in the design of `part` (the list's parts column);
// fails (ExitCode::kDeviceUnavailable) when the list has none.
const RfmTop& rfm_top_for(RfmArch arch, bool single_precision, Part part);

// The shipped top of this architecture and precision in the design of `part` that holds n matches, or nullptr.
const RfmTop* rfm_top_holding(RfmArch arch, bool single_precision, Part part, int n);

// Bytes one refinement of n matches moves each way through `top`'s ports.
template <class T>
TransferBytes rfm_top_transfer_bytes(const RfmTop& top, int n, const RfmParams<T>& params);

// Refines on `top` through options.backend (kCsim or kXrt): rows are the normalised matches (x1 y1 x2 y2),
// F_init and F_out row-major 3x3, params as the template kernel takes them. Returns what the template
// kernel returns for the same input. Fails naming the top when n exceeds its maximum.
template <class T>
RfmResult<T> run_rfm_top(const DeviceOptions& options, const RfmTop& top, const T (*rows)[4], int n,
                         const T F_init[9], const RfmParams<T>& params, T F_out[9]);

}  // namespace lmhls::device
