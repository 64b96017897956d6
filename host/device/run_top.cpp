#include "host/device/run_top.hpp"

#include "hls/sba/sba_layout.hpp"
#include "host/common/errors.hpp"

namespace lmhls::device {

void require_ok_status(const TopCall& call, int index, int calls) {
  if (call.status != static_cast<int>(sba::SbaStatus::kOk))
    fail(ExitCode::kDeviceUnavailable, "top " + call.top + " returned status " + std::to_string(call.status) +
                                           " on call " + std::to_string(index + 1) + " of " + std::to_string(calls));
}

void fail_no_call_holds(const char* top, const std::string& what) {
  fail(ExitCode::kDeviceUnavailable,
       std::string("top ") + top + ": " + what + " (no call of the top can hold it; use --backend template)");
}

}  // namespace lmhls::device
