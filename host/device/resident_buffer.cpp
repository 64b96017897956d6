#include "host/device/resident_buffer.hpp"

#include <atomic>

#include "host/device/xrt_runtime.hpp"

namespace lmhls::device {

ResidentId::ResidentId() {
  static std::atomic<std::uint64_t> next{1};
  id_ = next.fetch_add(1);
}

ResidentId::~ResidentId() {
  if (id_ != 0) release_resident(id_);
}

}  // namespace lmhls::device
