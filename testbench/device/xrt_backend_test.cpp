// The XRT backend without a board (this machine, CI): each missing piece is one line naming it, with the
// device exit code. The run itself (buffers, syncs, the return register) needs a card: docs/deploy.md.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>

#include "host/common/errors.hpp"
#include "host/device/rfm_top.hpp"
#include "host/device/xrt_runtime.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"
#include "testbench/common/temp_dir.hpp"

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
  const RfmTop& top = rfm_top_for(RfmArch::kStream, false);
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

}  // namespace
}  // namespace lmhls::device
