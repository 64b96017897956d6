// A hand-made xclbin for the XRT backend's checks that need no device: the sections XRT reads to describe a
// kernel's arguments and the banks they connect to (MEM_TOPOLOGY, IP_LAYOUT, CONNECTIVITY and the
// EMBEDDED_METADATA XML), laid out as xrt/xclbin.h declares them, and no bitstream. xrt::xclbin parses it as
// it would a v++ link's output, so the checks run on the same calls they make on a real one.
#pragma once

#include <string>
#include <vector>

namespace lmhls::test {

struct FakeArg {
  std::string name;
  bool pointer = true;  // an m_axi array (connected to `bank`), else a scalar in the register map
  int bank = 0;         // index into FakeXclbin::banks; -1: a pointer connected to no bank
  int last_bank = -1;   // connected to the banks bank..last_bank (a range, as sp=...:HBM[a:b]); -1: one bank
};

struct FakeKernel {
  std::string name;
  std::vector<FakeArg> args;
};

struct FakeBank {
  std::string tag;
  unsigned long long size_kb;
};

struct FakeXclbin {
  std::vector<FakeBank> banks;
  std::vector<FakeKernel> kernels;
};

// Writes `x` to `path` as an xclbin file.
void write_fake_xclbin(const std::string& path, const FakeXclbin& x);

}  // namespace lmhls::test
