// The external memory one design of the shipped SBA tops of a precision addresses at once: every top's m_axi
// arrays at their depths (each top's kDeviceBytes, which scripts/check_hls_ports.py holds equal to its
// pragmas' depths times its bundles' widths). The hardware model checks it against the part's DDR.
#pragma once

namespace lmhls::device {

long sba_design_device_bytes(bool single_precision);

}  // namespace lmhls::device
