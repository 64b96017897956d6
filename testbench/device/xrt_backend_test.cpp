// The XRT backend without a board (this machine, CI): each missing piece is one line naming it, with the
// device exit code; the xclbin checks that need no device run on hand-made xclbins (fake_xclbin.hpp) that
// XRT parses as it would a linked design. The run itself (buffers, syncs, the return register) needs a
// card: docs/deploy.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "host/common/errors.hpp"
#include "host/device/design_memory.hpp"
#include "host/device/rfm_top.hpp"
#include "host/device/xrt_runtime.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"
#include "testbench/common/temp_dir.hpp"
#include "testbench/device/fake_xclbin.hpp"

namespace lmhls::device {
namespace {

// The message of the UserError `step` throws; fails the test when it throws none or another exit code.
std::string device_error(const std::function<void()>& step) {
  try {
    step();
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), ExitCode::kDeviceUnavailable) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

// An environment variable set or unset for one scope.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    if (value) setenv(name, value, 1);
    else unsetenv(name);
  }
  ~ScopedEnv() {
    if (had_) setenv(name_, old_.c_str(), 1);
    else unsetenv(name_);
  }

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

RefineResult refine_on_xrt(const std::string& xclbin) {
  TwoViewSpec spec;
  spec.matches = 64;
  const TwoView v = make_two_view(spec);
  RefineOptions o;
  o.device.backend = Backend::kXrt;
  o.device.xclbin = xclbin;
  return refine_fundamental(v.noisy, eight_point_fundamental(v.noisy), o);
}

TEST(DeviceXrt, WithoutAnXclbinTheLineAsksForOne) {
  const std::string what = device_error([] { refine_on_xrt(""); });
  EXPECT_NE(what.find("--xclbin"), std::string::npos) << what;
}

TEST(DeviceXrt, WithoutTheRuntimeTheLineSaysWhichPartIsMissing) {
  const test::TempDir dir("xrt_backend");
  const std::string bin = dir / "kernel.xclbin";
  std::ofstream(bin) << "not an xclbin\n";
  if (!xrt_available()) {
    const std::string what = device_error([&] { refine_on_xrt(bin); });
    EXPECT_NE(what.find("no XRT backend"), std::string::npos) << what;
    return;
  }
  {
    const ScopedEnv unset("XILINX_XRT", nullptr);
    const std::string what = device_error([&] { refine_on_xrt(bin); });
    EXPECT_NE(what.find("no XRT device 0"), std::string::npos) << what;
    EXPECT_NE(what.find("XILINX_XRT"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
    const std::string listing = device_error([] { xrt_devices(); });
    EXPECT_NE(listing.find("no XRT device"), std::string::npos) << listing;
  }
  {
    // Set, but pointing at no runtime: XRT's own reason follows (the shim library it could not load on a
    // first attempt in the process; XRT keeps its state, so a later attempt says it cannot open device 0).
    const ScopedEnv wrong("XILINX_XRT", (dir / "no_runtime_here").c_str());
    const std::string what = device_error([&] { refine_on_xrt(bin); });
    EXPECT_NE(what.find("no XRT device 0: "), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
}

TEST(DeviceXrt, TheXclbinIsCheckedBeforeAnyDeviceIsTouched) {
  const test::TempDir dir("xrt_xclbin");
  const RfmTop& top = rfm_top_for(RfmArch::kStream, false, Part::kKc705);
  TopCall call{top.name, {}, 0};
  DeviceOptions o;
  o.backend = Backend::kXrt;
  o.xclbin = dir / "missing.xclbin";
  std::string what = device_error([&] { check_xclbin(o, call); });
  EXPECT_NE(what.find("no such xclbin"), std::string::npos) << what;
  EXPECT_NE(what.find("missing.xclbin"), std::string::npos) << what;
  if (!xrt_available()) return;
  o.xclbin = dir / "text.xclbin";
  std::ofstream(o.xclbin) << "xclbin2 but nothing after the magic\n";
  what = device_error([&] { check_xclbin(o, call); });
  EXPECT_NE(what.find("is not an xclbin"), std::string::npos) << what;
  // A whole header with the magic whose length field lies (1 TB): refused before XRT reads past the end.
  // Offsets of xrt/xclbin.h: the axlf header is 496 bytes, its m_length at byte 304.
  std::string head(496, '\0');
  head.replace(0, 8, std::string("xclbin2\0", 8));
  const unsigned long long lie = 1ull << 40;
  std::memcpy(&head[304], &lie, sizeof lie);
  o.xclbin = dir / "lying.xclbin";
  std::ofstream(o.xclbin, std::ios::binary) << head;
  what = device_error([&] { check_xclbin(o, call); });
  EXPECT_NE(what.find("not a whole xclbin"), std::string::npos) << what;
  EXPECT_NE(what.find("1099511627776"), std::string::npos) << what;
}

// A kernel of the xclbin against the call the device layer would make: found, the same arguments, every
// array in a bank that holds it; each failure one line naming the kernel, the argument or the bank.
TEST(DeviceXrt, AnXclbinsKernelIsCheckedAgainstTheCallWithoutADevice) {
  if (!xrt_available()) GTEST_SKIP() << "this build has no XRT backend";
  const test::TempDir dir("xrt_fake");
  test::FakeXclbin x;
  x.banks = {{"bank0", 1024}, {"bank1", 4}};  // 1 MiB and 4 KiB
  x.kernels = {{"k", {{"n", false, 0}, {"in", true, 0}, {"out", true, 1}}}};
  DeviceOptions o;
  o.backend = Backend::kXrt;
  o.xclbin = dir / "fake.xclbin";
  test::write_fake_xclbin(o.xclbin, x);
  int n = 1;
  std::vector<char> in(2048), out(4096), big(8192);
  auto call = [&](const std::string& top, std::vector<char>& o_buf) {
    return TopCall{top,
                   {{TopArg::Kind::kScalar, "n", &n, sizeof n},
                    {TopArg::Kind::kIn, "in", in.data(), in.size()},
                    {TopArg::Kind::kOut, "out", o_buf.data(), o_buf.size()}},
                   0};
  };
  check_xclbin(o, call("k", out));  // fits: no error
  std::string what = device_error([&] { check_xclbin(o, call("other", out)); });
  EXPECT_NE(what.find("has no kernel other (it has: k)"), std::string::npos) << what;
  what = device_error([&] { check_xclbin(o, call("k", big)); });
  EXPECT_NE(what.find("argument out needs 8192 bytes, more than bank bank1 holds (4096)"), std::string::npos) << what;
  TopCall fewer = call("k", out);
  fewer.args.pop_back();
  what = device_error([&] { check_xclbin(o, fewer); });
  EXPECT_NE(what.find("has 3 arguments, the shipped top 2"), std::string::npos) << what;
  x.kernels[0].args[2].bank = -1;
  test::write_fake_xclbin(o.xclbin, x);
  what = device_error([&] { check_xclbin(o, call("k", out)); });
  EXPECT_NE(what.find("argument out of kernel k is not connected to a memory bank"), std::string::npos) << what;
  for (const std::string& line : {what}) EXPECT_EQ(line.find('\n'), std::string::npos);
}

// An argument linked to a range of banks (the U55C's resident buffers on HBM[0:7], make_connectivity.py) holds
// what the range holds: a buffer over one bank but within the range passes, one over the range is refused.
TEST(DeviceXrt, AnArgumentOnARangeOfBanksHoldsTheRange) {
  if (!xrt_available()) GTEST_SKIP() << "this build has no XRT backend";
  const test::TempDir dir("xrt_range");
  test::FakeXclbin x;
  x.banks = {{"HBM[0]", 4}, {"HBM[1]", 4}, {"HBM[2]", 4}};  // 4 KiB each
  x.kernels = {{"k", {{"n", false, 0}, {"jac", true, 0}}}};
  x.kernels[0].args[1].last_bank = 2;
  DeviceOptions o;
  o.backend = Backend::kXrt;
  o.xclbin = dir / "range.xclbin";
  test::write_fake_xclbin(o.xclbin, x);
  int n = 1;
  std::vector<char> within(3 * 4096), over(3 * 4096 + 1);
  auto call = [&](std::vector<char>& buf) {
    return TopCall{"k", {{TopArg::Kind::kScalar, "n", &n, sizeof n}, {TopArg::Kind::kIn, "jac", buf.data(), buf.size()}}, 0};
  };
  check_xclbin(o, call(within));  // three banks of 4 KiB: no error
  const std::string what = device_error([&] { check_xclbin(o, call(over)); });
  EXPECT_NE(what.find("argument jac needs 12289 bytes, more than bank HBM[0] and the others of its range hold (12288)"),
            std::string::npos)
      << what;
}

// The buffers kept on the board need each pair of arguments that share one in one bank: an xclbin linked
// otherwise is refused before any call, naming both arguments and both banks; one with the pairs together
// passes, and one without a pair's kernels leaves it to the calls.
TEST(DeviceXrt, ResidentPairsInTwoBanksAreRefusedBeforeAnyCall) {
  if (!xrt_available()) GTEST_SKIP() << "this build has no XRT backend";
  const test::TempDir dir("xrt_pairs");
  for (const bool single : {true, false}) {
    const std::vector<SharedArgument> pairs = resident_argument_pairs(single, Part::kU55c);
    ASSERT_EQ(pairs.size(), 3u);
    test::FakeXclbin x;
    x.banks = {{"DDR[0]", 1 << 20}, {"DDR[1]", 1 << 20}};
    // Each pair's two arguments in bank 1, every kernel with one more argument in bank 0.
    for (const SharedArgument& p : pairs)
      for (const std::pair<std::string, std::string>& end : {std::pair{p.writer_top, p.writer_arg}, std::pair{p.reader_top, p.reader_arg}}) {
        const std::string& top = end.first;
        const std::string& arg = end.second;
        auto k = std::find_if(x.kernels.begin(), x.kernels.end(), [&](const test::FakeKernel& f) { return f.name == top; });
        if (k == x.kernels.end()) k = x.kernels.insert(x.kernels.end(), test::FakeKernel{top, {{"other", true, 0}}});
        k->args.push_back({arg, true, 1});
      }
    DeviceOptions o;
    o.backend = Backend::kXrt;
    o.xclbin = dir / "pairs.xclbin";
    test::write_fake_xclbin(o.xclbin, x);
    check_shared_banks(o, pairs);  // together: no error
    // The Y blocks' reader moved to bank 0.
    for (test::FakeKernel& k : x.kernels)
      if (k.name == pairs[2].reader_top)
        for (test::FakeArg& a : k.args)
          if (a.name == pairs[2].reader_arg) a.bank = 0;
    test::write_fake_xclbin(o.xclbin, x);
    const std::string what = device_error([&] { check_shared_banks(o, pairs); });
    EXPECT_NE(what.find(pairs[2].reader_top + ".y reads the Y blocks " + pairs[2].writer_top + ".y leaves on the board"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("banks DDR[1] and DDR[0]"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
    // Without the right-hand-side kernel the pair is the calls' to check.
    x.kernels.erase(std::remove_if(x.kernels.begin(), x.kernels.end(),
                                   [&](const test::FakeKernel& k) { return k.name == pairs[2].reader_top; }),
                    x.kernels.end());
    test::write_fake_xclbin(o.xclbin, x);
    check_shared_banks(o, pairs);
  }
}

}  // namespace
}  // namespace lmhls::device
