#include "host/device/design_memory.hpp"

#include "hls/sba/camera_blocks.hpp"
#include "hls/sba/y_blocks.hpp"
#include "host/device/camera_blocks_top.hpp"
#include "host/device/e_rhs_top.hpp"
#include "host/device/jacobian_top.hpp"
#include "host/device/y_blocks_top.hpp"
#include "host/device/shipped_tops.hpp"  // generated from hls/tops/shipped_tops.txt

namespace lmhls::device {
namespace {

// The bytes of the buffers kept on the board: both record buffers, W, Y.
struct ResidentBytes {
  long records, w, y;
  long total() const { return records + w + y; }
};

template <class T>
ResidentBytes resident_buffer_bytes(long nnz) {
  constexpr long word = sizeof(AxiWord512<T>);
  return {nnz * word * 2 * sba::CameraBlocksWords<T>::kRecord, nnz * word * sba::CameraBlocksWords<T>::kBlock,
          nnz * word * sba::YWords<T>::kBlock};
}

bool within(long bytes, long limit) { return limit < 0 || bytes <= limit; }

}  // namespace

ResidentRanges resident_ranges(const PartSpec& part) {
  return {part.records_range_bytes, part.w_range_bytes, part.y_range_bytes};
}

SbaDesignMemory sba_design_memory(bool single_precision, Part part, long nnz, long budget, const ResidentRanges& ranges) {
  long all = 0, resident_ports = 0;
#define LMHLS_ADD_TOP_BYTES(name, scalar, parts) \
  if ((sizeof(scalar) == 4) == single_precision && ((parts) & part_mask(part)) != 0) all += tops::name##_config::kDeviceBytes;
  LMHLS_SHIPPED_JACOBIAN_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_CAMBLOCKS_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_PTBLOCKS_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_VINV_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_YBLOCKS_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_SBA_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_ERHS_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_PCG_TOPS(LMHLS_ADD_TOP_BYTES)
  LMHLS_SHIPPED_BACKSUB_TOPS(LMHLS_ADD_TOP_BYTES)
#undef LMHLS_ADD_TOP_BYTES
#define LMHLS_RESIDENT_PORT(name, scalar, parts, depth, bundle)                                     \
  if ((sizeof(scalar) == 4) == single_precision && ((parts) & part_mask(part)) != 0)                  \
    resident_ports += static_cast<long>(tops::name##_config::depth) * (tops::name##_config::bundle / 8L);
#define LMHLS_JACOBIAN_PORTS(name, scalar, parts) LMHLS_RESIDENT_PORT(name, scalar, parts, kJacDepth, kAxiBits_gmem_jac)
#define LMHLS_CAMBLOCKS_PORTS(name, scalar, parts)                          \
  LMHLS_RESIDENT_PORT(name, scalar, parts, kJacDepth, kAxiBits_gmem_jac) \
  LMHLS_RESIDENT_PORT(name, scalar, parts, kWDepth, kAxiBits_gmem_w)
#define LMHLS_YBLOCKS_PORTS(name, scalar, parts)                        \
  LMHLS_RESIDENT_PORT(name, scalar, parts, kWDepth, kAxiBits_gmem_w) \
  LMHLS_RESIDENT_PORT(name, scalar, parts, kOutDepth, kAxiBits_gmem_out)
#define LMHLS_ERHS_PORTS(name, scalar, parts) LMHLS_RESIDENT_PORT(name, scalar, parts, kYDepth, kAxiBits_gmem_y)
  LMHLS_SHIPPED_JACOBIAN_TOPS(LMHLS_JACOBIAN_PORTS)
  LMHLS_SHIPPED_CAMBLOCKS_TOPS(LMHLS_CAMBLOCKS_PORTS)
  LMHLS_SHIPPED_YBLOCKS_TOPS(LMHLS_YBLOCKS_PORTS)
  LMHLS_SHIPPED_ERHS_TOPS(LMHLS_ERHS_PORTS)
#undef LMHLS_ERHS_PORTS
#undef LMHLS_YBLOCKS_PORTS
#undef LMHLS_CAMBLOCKS_PORTS
#undef LMHLS_JACOBIAN_PORTS
#undef LMHLS_RESIDENT_PORT
  SbaDesignMemory m;
  const ResidentBytes b = single_precision ? resident_buffer_bytes<float>(nnz) : resident_buffer_bytes<double>(nnz);
  m.resident = all - resident_ports + b.total() <= budget && within(b.records, ranges.records) &&
               within(b.w, ranges.w) && within(b.y, ranges.y);
  m.tops_bytes = m.resident ? all - resident_ports : all;
  m.resident_bytes = m.resident ? b.total() : 0;
  return m;
}

std::string shipped_top_parts(const std::string& name) {
  unsigned mask = 0;
#define LMHLS_TOP_PARTS(top, scalar, parts) \
  if (name == #top) mask = (parts);
#define LMHLS_RFM_TOP_PARTS(top, arch, scalar, parts) LMHLS_TOP_PARTS(top, scalar, parts)
  LMHLS_SHIPPED_RFM_TOPS(LMHLS_RFM_TOP_PARTS)
  LMHLS_SHIPPED_JACOBIAN_TOPS(LMHLS_TOP_PARTS)
  LMHLS_SHIPPED_CAMBLOCKS_TOPS(LMHLS_TOP_PARTS)
  LMHLS_SHIPPED_PTBLOCKS_TOPS(LMHLS_TOP_PARTS)
  LMHLS_SHIPPED_VINV_TOPS(LMHLS_TOP_PARTS)
  LMHLS_SHIPPED_YBLOCKS_TOPS(LMHLS_TOP_PARTS)
  LMHLS_SHIPPED_SBA_TOPS(LMHLS_TOP_PARTS)
  LMHLS_SHIPPED_ERHS_TOPS(LMHLS_TOP_PARTS)
  LMHLS_SHIPPED_PCG_TOPS(LMHLS_TOP_PARTS)
  LMHLS_SHIPPED_BACKSUB_TOPS(LMHLS_TOP_PARTS)
#undef LMHLS_RFM_TOP_PARTS
#undef LMHLS_TOP_PARTS
  std::string out;
  for (const Part p : {Part::kKc705, Part::kU55c})
    if ((mask & part_mask(p)) != 0) out += (out.empty() ? "" : ", ") + std::string(part_spec(p).name);
  return out;
}

std::vector<SharedArgument> resident_argument_pairs(bool single_precision, Part part) {
  const std::string jacobian = jacobian_top_for(single_precision, part).name,
                    blocks = camera_blocks_top_for(single_precision, part).name,
                    y = y_blocks_top_for(single_precision, part).name, e = e_rhs_top_for(single_precision, part).name;
  return {{jacobian, "jac", blocks, "jac", "Jacobian records"}, {blocks, "w", y, "w", "W blocks"}, {y, "y", e, "y", "Y blocks"}};
}

}  // namespace lmhls::device
