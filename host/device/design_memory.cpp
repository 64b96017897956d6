#include "host/device/design_memory.hpp"

#include "host/device/shipped_tops.hpp"  // generated from hls/tops/shipped_tops.txt

namespace lmhls::device {

long sba_design_device_bytes(bool single_precision) {
  long bytes = 0;
#define LMHLS_ADD_TOP_BYTES(name, scalar) \
  if ((sizeof(scalar) == 4) == single_precision) bytes += tops::name##_config::kDeviceBytes;
  LMHLS_SHIPPED_JACOBIAN_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_CAMBLOCKS_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_PTBLOCKS_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_VINV_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_YBLOCKS_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_SBA_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_ERHS_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_BACKSUB_TOPS(LMHLS_ADD_TOP_BYTES)
#undef LMHLS_ADD_TOP_BYTES
  return bytes;
}

}  // namespace lmhls::device
