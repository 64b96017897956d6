// The external memory one design of the shipped SBA tops of a precision addresses at once: every top's m_axi
// arrays at their depths (each top's kDeviceBytes, which scripts/check_hls_ports.py holds equal to its
// pragmas' depths times its bundles' widths), and, for a problem of nnz observations, the buffers that
// stay on the board between tops (resident_buffer.hpp: two of Jacobian records, the accepted point's and
// the candidate's, W and Y). The ports that address a resident buffer (jac of the linearisation and
// camera-blocks tops, w of the camera-blocks and Y-block tops, y of the Y-block and right-hand-side tops)
// then need no arrays of their own. The buffers stay on the board only when the whole fits the part's
// memory; else they go through the host and every port has its array. The hardware model reports the
// total against the part's DDR, and the adjuster places the buffers by the same decision.
#pragma once

#include <string>
#include <vector>

#include "host/device/part.hpp"
#include "host/device/xrt_runtime.hpp"

namespace lmhls::device {

struct SbaDesignMemory {
  bool resident = false;     // the records, W and Y stay on the board
  long tops_bytes = 0;       // the tops' own arrays (without the resident ports' when resident)
  long resident_bytes = 0;   // the resident buffers (0 when they go through the host)
  long total() const { return tops_bytes + resident_bytes; }
};

// The part's limits on each resident buffer (PartSpec's ranges: the records, both, W and Y): on the U55C the
// pseudo-channel ranges the link configuration gives them; default, none beyond the budget.
struct ResidentRanges {
  long records = -1, w = -1, y = -1;  // bytes; -1: no limit of its own
};
ResidentRanges resident_ranges(const PartSpec& part);

// The design of `part` (its shipped tops) on a problem of `nnz` observations in `budget` bytes of external
// memory whose resident buffers must each fit its range.
SbaDesignMemory sba_design_memory(bool single_precision, Part part, long nnz, long budget,
                                  const ResidentRanges& ranges = {});

// The resident ports as pairs of the shipped tops of a precision in the design of `part`: each buffer's
// writer and reader, which an xclbin must connect to one bank (check_shared_banks).
std::vector<SharedArgument> resident_argument_pairs(bool single_precision, Part part);

// The parts whose design shipped top `name` belongs to, as the list names them ("kc705", "u55c" or
// "kc705, u55c"); empty for a name the list does not hold.
std::string shipped_top_parts(const std::string& name);

}  // namespace lmhls::device
