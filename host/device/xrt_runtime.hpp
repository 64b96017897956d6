// The XRT backend: one call of a shipped top in an xclbin on a board, through XRT's native C++ API.
//
// Order of the checks, so that the first missing piece is the one named: --xclbin given; the device (XRT's
// own message: no runtime set up, no shim library, no card); the file readable, an xclbin, the top's kernel
// in it with the argument list of the call, each buffer within the memory bank its argument is connected
// to; the load, the kernel handle. Buffers are allocated in the bank of their argument
// (kernel.group_id), written and synced to the device, the run started and waited for, outputs synced back.
// The device, the loaded xclbin, each top's kernel handle and its buffers are kept for the next call (one
// session per process, for one device and xclbin; xrt_runtime.cpp says what is kept and when it grows), so
// the file is read and the xclbin loaded once, not once per call.
// Every failure is one line and ExitCode::kDeviceUnavailable. Built only when libxrt-dev was found
// (LMHLS_HAVE_XRT); otherwise the call says so.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "host/device/backend.hpp"
#include "host/device/top_call.hpp"

namespace lmhls::device {

// Runs `call` on options.device with options.xclbin loaded; sets call.status from the top's return register.
void run_on_xrt(const DeviceOptions& options, TopCall& call);

// The xclbin checks of run_on_xrt alone (no device needed): fails on the first that does not hold.
void check_xclbin(const DeviceOptions& options, const TopCall& call);

// The XRT devices of this machine, "name (bdf)" each; fails when there are none or no runtime.
std::vector<std::string> xrt_devices();

// Two arguments that address one buffer kept on the board (resident_buffer.hpp): the top that writes it
// and a top that reads it, and what the buffer holds (for the message).
struct SharedArgument {
  std::string writer_top, writer_arg, reader_top, reader_arg, what;
};
// Fails (one line, ExitCode::kDeviceUnavailable) when options.xclbin connects the two arguments of a pair
// to different memory banks, so a design linked with another connectivity is refused before any call
// rather than at the reader's first. A pair whose kernel or argument the xclbin lacks, or that has no bank,
// is left to the call's own checks. Reads the file only: no device.
void check_shared_banks(const DeviceOptions& options, const std::vector<SharedArgument>& pairs);

// The m_axi arguments of one kernel of options.xclbin that are connected to one bank (their first), for every
// kernel and bank where there are two or more. The --part u55c model gives each bundle a pseudo channel of
// its own (hls/fpu/memory_model.hpp, "Channels"), so a design linked otherwise is slower than it says. Reads
// the file only: no device.
struct SharedBank {
  std::string kernel, bank;
  std::vector<std::string> args;
};
std::vector<SharedBank> banks_shared_within_kernels(const DeviceOptions& options);

// The kernels options.xclbin holds, by name (the file only: no device).
std::vector<std::string> xclbin_kernels(const DeviceOptions& options);

// Frees the board memory of resident buffer `id` (resident_buffer.hpp) if the session holds it; no-op
// otherwise (and in a build without XRT).
void release_resident(std::uint64_t id);

}  // namespace lmhls::device
