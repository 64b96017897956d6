// One call of a shipped SBA top where the options say, and the checks every SBA top's host side makes of
// it: the call on the board through XRT or through the top's C-simulation entry, its status, and the one
// line that names what no call can hold.
#pragma once

#include <string>

#include "host/device/backend.hpp"
#include "host/device/top_call.hpp"
#include "host/device/xrt_runtime.hpp"

namespace lmhls::device {

// Runs `call` on the board (--backend xrt) or as `csim()`, the top's C-simulation entry applied to the
// call's buffers, which returns the top's status; the status lands in call.status.
template <class Csim>
void run_top_call(const DeviceOptions& options, TopCall& call, const Csim& csim) {
  if (options.backend == Backend::kXrt)
    run_on_xrt(options, call);
  else
    call.status = csim();
}

// Fails (ExitCode::kDeviceUnavailable) unless call `index` (0-based) of `calls` returned SbaStatus::kOk.
void require_ok_status(const TopCall& call, int index, int calls);

// Fails (ExitCode::kDeviceUnavailable): top `top` cannot hold `what` in any call.
[[noreturn]] void fail_no_call_holds(const char* top, const std::string& what);

}  // namespace lmhls::device
