// Where a kernel runs: the C++ template called directly (the CPU path), the shipped tops' extern "C"
// functions in C-simulation, or the tops on a board through XRT. One choice for every front end
// (lmhls refine / ba / colmap, the Python module); the device layer (this folder) implements the last two.
#pragma once

#include <string>

#include "host/device/part.hpp"

namespace lmhls::device {

enum class Backend {
  kTemplate,  // the kernel template, compiled for the CPU (fastest here; no top, no buffers)
  kCsim,      // the shipped top called in-process with the exact buffers its ports take
  kXrt,       // the shipped top in an xclbin on an Alveo/Versal board, through the Xilinx Runtime
};

struct DeviceOptions {
  Backend backend = Backend::kTemplate;
  std::string xclbin;    // kXrt: the FPGA binary holding the top (v++ -l output)
  unsigned device = 0;   // kXrt: device index as xbutil lists it
  // The board the tops run on and the hardware model prices (--part): its host link prices the transfers.
  Part part = Part::kKc705;
  // External memory of the board the tops' arrays and the buffers kept on it between tops may use
  // (design_memory.hpp): the part's (ba::to_options sets it from --part).
  long board_memory_bytes = Kc705Memory::kExternalMemoryBytes;
};

const char* backend_name(Backend b);
// "template" | "csim" | "xrt"; anything else is a usage error naming the value.
Backend parse_backend(const std::string& text);
// Whether this build carries the XRT backend (libxrt-dev found at configure time).
bool xrt_available();

}  // namespace lmhls::device
