// The generated U55C link configurations (scripts/vitis/make_connectivity.py) against what the device layer
// and the hardware model assume: every SBA top of the precision instantiated once; each buffer the device
// layer keeps on the board (design_memory.hpp, resident_argument_pairs) on one range of pseudo channels
// shared by its writer and reader; every other bundle of a top on a pseudo channel of its own (the PCG tops'
// S tiles, more than one channel's 512 MiB, on as many consecutive ones as they need), outside the
// resident ranges (memory_model.hpp, "Channels": a bundle moves one channel's bytes, a top's bundles never
// share one); and the ranges large enough for the issue's largest problems.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "hls/fpu/memory_model.hpp"
#include "hls/sba/pcg_solve_packed.hpp"
#include "host/device/back_sub_top.hpp"
#include "host/device/camera_blocks_top.hpp"
#include "host/device/design_memory.hpp"
#include "host/device/e_rhs_top.hpp"
#include "host/device/jacobian_top.hpp"
#include "host/device/pcg_top.hpp"
#include "host/device/point_blocks_top.hpp"
#include "host/device/s_tile_top.hpp"
#include "host/device/v_inverse_top.hpp"
#include "host/device/y_blocks_top.hpp"

namespace lmhls::device {
namespace {

struct Bank {
  int lo = -1, hi = -1;  // pseudo channels lo..hi (one when lo == hi)
  bool range() const { return hi > lo; }
};

struct Connectivity {
  std::vector<std::string> kernels;                      // nk=, in order
  std::map<std::string, std::map<std::string, Bank>> sp;  // compute unit -> argument -> bank
};

Connectivity read_connectivity(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path << " is missing (the hls-connectivity target writes it)";
  Connectivity c;
  const std::regex nk(R"(^nk=(\w+):1:(\w+)$)"), sp(R"(^sp=(\w+)\.(\w+):HBM\[(\d+)(?::(\d+))?\]$)");
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, nk)) {
      EXPECT_EQ(m[2].str(), m[1].str() + "_1");
      c.kernels.push_back(m[1].str());
    } else if (std::regex_match(line, m, sp)) {
      Bank b;
      b.lo = std::stoi(m[3].str());
      b.hi = m[4].matched ? std::stoi(m[4].str()) : b.lo;
      EXPECT_TRUE(c.sp[m[1].str()].emplace(m[2].str(), b).second) << "argument connected twice: " << line;
    } else {
      EXPECT_TRUE(line.empty() || line[0] == '#' || line == "[connectivity]" || line == "kernel_frequency=0:200")
          << "unexpected line: " << line;
    }
  }
  return c;
}

class U55cConnectivity : public ::testing::TestWithParam<bool> {};

TEST_P(U55cConnectivity, EveryBundleWhereTheModelAndTheDeviceLayerPutIt) {
  const bool single = GetParam();
  const Connectivity c = read_connectivity(std::string(LMHLS_BINARY_DIR) + "/handoff/vitis/connectivity_u55c_sba_" +
                                           (single ? "float" : "double") + ".cfg");
  const std::set<std::string> tops = {jacobian_top_for(single, Part::kU55c).name,     camera_blocks_top_for(single, Part::kU55c).name,
                                      point_blocks_top_for(single, Part::kU55c).name, v_inverse_top_for(single, Part::kU55c).name,
                                      y_blocks_top_for(single, Part::kU55c).name,     s_tile_top_for(single, Part::kU55c).name,
                                      e_rhs_top_for(single, Part::kU55c).name,        back_sub_top_for(single, Part::kU55c).name,
                                      pcg_top_or_null(single, Part::kU55c)->name};
  EXPECT_EQ(std::set<std::string>(c.kernels.begin(), c.kernels.end()), tops);
  EXPECT_EQ(c.kernels.size(), tops.size());

  std::set<std::pair<std::string, std::string>> resident;
  std::vector<Bank> ranges;
  for (const SharedArgument& p : resident_argument_pairs(single, Part::kU55c)) {
    SCOPED_TRACE(p.what);
    const Bank w = c.sp.at(p.writer_top + "_1").at(p.writer_arg), r = c.sp.at(p.reader_top + "_1").at(p.reader_arg);
    EXPECT_EQ(w.lo, r.lo);
    EXPECT_EQ(w.hi, r.hi);
    EXPECT_TRUE(w.range()) << "a resident buffer spans pseudo channels (each holds 512 MiB)";
    // The range is the one the part's description gives the buffer (design_memory.hpp checks against it).
    const long bytes = static_cast<long>(w.hi - w.lo + 1) * (512L << 20);
    const long expected = p.writer_arg == "jac" ? AlveoU55cMemory::kRecordsRangeBytes
                          : p.writer_arg == "w" ? AlveoU55cMemory::kWRangeBytes
                                                : AlveoU55cMemory::kYRangeBytes;
    EXPECT_EQ(bytes, expected) << p.writer_arg;
    resident.insert({p.writer_top, p.writer_arg});
    resident.insert({p.reader_top, p.reader_arg});
    ranges.push_back(w);
  }
  std::set<int> in_ranges;
  for (const Bank& b : ranges)
    for (int pc = b.lo; pc <= b.hi; ++pc) in_ranges.insert(pc);
  const long range_bytes = static_cast<long>(in_ranges.size()) * (512L << 20);
  // 5e6 observations (the issue's size): the two record buffers, W and Y fit the ranges together.
  EXPECT_LE(sba_design_memory(single, Part::kU55c, 5000000, AlveoU55cMemory::kExternalMemoryBytes).resident_bytes, range_bytes);

  for (const std::string& top : c.kernels) {
    SCOPED_TRACE(top);
    std::set<int> own;
    for (const auto& [arg, bank] : c.sp.at(top + "_1")) {
      EXPECT_GE(bank.lo, 0);
      EXPECT_LT(bank.hi, AlveoU55cMemory::kMemoryChannels);
      if (resident.count({top, arg})) continue;
      // One PC, but for an array of more than one PC's 512 MiB: exactly the PCs it needs (the PCG tops' S).
      const bool big_s = top.rfind("sba_pcg_", 0) == 0 && arg == "s";
      const long s_bytes = static_cast<long>(pcg_top_or_null(single, Part::kU55c)->max_pairs) * 64 *
                           (single ? sba::PcgWords<float>::kTile : sba::PcgWords<double>::kTile);
      EXPECT_EQ(bank.hi - bank.lo + 1, big_s ? (s_bytes + (512L << 20) - 1) / (512L << 20) : 1) << arg;
      for (int pc = bank.lo; pc <= bank.hi; ++pc) {
        EXPECT_TRUE(own.insert(pc).second) << arg << " shares HBM[" << pc << "] with another bundle";
        EXPECT_FALSE(in_ranges.count(pc)) << arg << " is inside a resident range";
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Precisions, U55cConnectivity, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "Float" : "Double"; });

}  // namespace
}  // namespace lmhls::device
