// BAL reader and writer: round trip, and one distinct error per class of malformed input.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include "host/ba/bal_problem.hpp"
#include "host/ba/synthetic.hpp"
#include "host/common/errors.hpp"
#include "testbench/common/alloc_counter.hpp"

namespace lmhls::ba {
namespace {

// 2 cameras, 2 points, 4 observations.
const char* kValid =
    "2 2 4\n"
    "0 0 1.5 -2.5\n0 1 3.0 4.0\n1 0 -1.0 0.5\n1 1 2.0 2.0\n"
    "0.01\n0.02\n0.03\n0.1\n0.2\n-5\n500\n0.001\n0.0001\n"
    "-0.01\n0.02\n-0.03\n-0.1\n0.2\n-5\n510\n0.002\n0.0002\n"
    "0.1 0.2 0.3\n-0.1 -0.2 0.4\n";

// Parses text expected to fail; returns the message after checking the exit code.
std::string error_of(const std::string& text, ExitCode code = ExitCode::kInputMalformed) {
  try {
    parse_bal(text, "test.bal");
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one-line message";
    EXPECT_EQ(std::string(e.what()).rfind("test.bal", 0), 0u) << "names the input: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "accepted malformed input:\n" << text;
  return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(BalIo, ParsesValidFile) {
  const BalProblem p = parse_bal(kValid, "test.bal");
  EXPECT_EQ(p.num_cameras, 2);
  EXPECT_EQ(p.num_points, 2);
  EXPECT_EQ(p.num_observations, 4);
  EXPECT_EQ(p.obs_camera[2], 1);
  EXPECT_EQ(p.obs_point[1], 1);
  EXPECT_DOUBLE_EQ(p.observations[1], -2.5);
  EXPECT_DOUBLE_EQ(p.cameras[6], 500);
  EXPECT_DOUBLE_EQ(p.cameras[9 + 8], 0.0002);
  EXPECT_DOUBLE_EQ(p.points[5], 0.4);
}

TEST(BalIo, RoundTripIsExact) {
  SyntheticOptions o;
  o.cameras = 4;
  o.points = 30;
  const BalProblem a = make_synthetic(o).initial;
  const BalProblem b = parse_bal(format_bal(a), "roundtrip");
  EXPECT_EQ(a.obs_camera, b.obs_camera);
  EXPECT_EQ(a.obs_point, b.obs_point);
  EXPECT_EQ(a.observations, b.observations);  // 17 significant digits: exact
  EXPECT_EQ(a.cameras, b.cameras);
  EXPECT_EQ(a.points, b.points);
  EXPECT_DOUBLE_EQ(bal_cost(a), bal_cost(b));
}

TEST(BalIo, WriterIsAtomicAndReaderReadsIt) {
  const std::string path = ::testing::TempDir() + "lmhls_bal_io_roundtrip_" + std::to_string(getpid()) + ".bal";
  const BalProblem a = parse_bal(kValid, "test.bal");
  write_bal(path, a);
  const BalProblem b = read_bal(path);
  EXPECT_EQ(a.cameras, b.cameras);
  std::remove(path.c_str());
  EXPECT_THROW(write_bal("/nonexistent-dir/x.bal", a), UserError);
  try {
    read_bal("/nonexistent-dir/x.bal");
    ADD_FAILURE();
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), ExitCode::kInputMissing);
  }
}

TEST(BalIo, TruncatedFile) {
  const std::string t(kValid);
  EXPECT_NE(error_of(t.substr(0, t.size() - 6)).find("truncated"), std::string::npos);
  EXPECT_NE(error_of("2 2 4\n0 0 1.5 -2.5\n0 1 3.0 4.0\n1 0 -1.0 0.5\n1 1 2.0 2.0\n0.01 0.02 0.03 0.1 0.2 -5 500 "
                     "0.001 0.0001 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1 2 3 4 5")
                .find("truncated"),
            std::string::npos);
  EXPECT_NE(error_of("").find("truncated"), std::string::npos);
  EXPECT_NE(error_of("2 2").find("truncated"), std::string::npos);
}

TEST(BalIo, NegativeOrZeroCounts) {
  EXPECT_NE(error_of(replace(kValid, "2 2 4", "-2 2 4")).find("must be positive"), std::string::npos);
  EXPECT_NE(error_of(replace(kValid, "2 2 4", "2 0 4")).find("must be positive"), std::string::npos);
}

TEST(BalIo, AbsurdCountsRejectedBeforeAllocating) {
  // A 30-byte file claiming a billion observations: rejected from the header alone, with a handful of
  // small allocations (message strings), not gigabytes.
  const std::string text = "10 1000 1000000000\n0 0 1 1\n";
  lmhls::test::AllocationScope scope;
  const std::string msg = error_of(text);
  EXPECT_NE(msg.find("exceeds the supported maximum"), std::string::npos) << msg;
  const std::string msg2 = error_of("10 1000 5000000\n0 0 1 1\n");
  EXPECT_NE(msg2.find("more than the"), std::string::npos) << msg2;
  EXPECT_LT(scope.count(), 200u);
  // Bytes, not only calls: one allocation sized from the header (a billion observations is 8 GB of x, y)
  // would pass a call count. The two messages and their exception objects need well under 4 KiB; 64 KiB
  // leaves room for the standard library's own buffers and is still 1000x below an 80 MB vector.
  EXPECT_LT(scope.bytes(), 64u << 10) << scope.bytes() << " bytes allocated";
  // More cameras than observations cannot give every camera one.
  EXPECT_NE(error_of(replace(kValid, "2 2 4", "5 2 4")).find("every camera and point needs one"), std::string::npos);
  // Integer overflow in the header.
  EXPECT_NE(error_of("99999999999999999999 1 1\n").find("out of range"), std::string::npos);
}

TEST(BalIo, IndexOutOfRange) {
  EXPECT_NE(error_of(replace(kValid, "1 0 -1.0", "2 0 -1.0")).find("camera index 2 out of range"), std::string::npos);
  EXPECT_NE(error_of(replace(kValid, "0 1 3.0", "0 7 3.0")).find("point index 7 out of range"), std::string::npos);
  EXPECT_NE(error_of(replace(kValid, "0 1 3.0", "0 -1 3.0")).find("point index -1 out of range"), std::string::npos);
}

TEST(BalIo, NonFiniteAndNonNumericValues) {
  EXPECT_NE(error_of(replace(kValid, "1.5 -2.5", "nan -2.5")).find("non-finite"), std::string::npos);
  EXPECT_NE(error_of(replace(kValid, "\n500\n", "\ninf\n")).find("non-finite"), std::string::npos);
  EXPECT_NE(error_of(replace(kValid, "-0.1 -0.2 0.4", "-0.1 1e999 0.4")).find("non-finite"), std::string::npos);
  EXPECT_NE(error_of(replace(kValid, "1.5 -2.5", "1.5 abc")).find("expected a number"), std::string::npos);
  EXPECT_NE(error_of(replace(kValid, "0 0 1.5", "0.5 0 1.5")).find("expected an integer"), std::string::npos);
}

TEST(BalIo, CameraOrPointWithoutObservation) {
  // Camera 1 loses its observations (both moved to camera 0).
  std::string t = replace(kValid, "1 0 -1.0 0.5\n1 1 2.0 2.0", "0 0 -1.0 0.5\n0 1 2.0 2.0");
  EXPECT_NE(error_of(t).find("camera 1 has no observation"), std::string::npos);
  t = replace(kValid, "0 1 3.0 4.0\n1 0 -1.0 0.5\n1 1 2.0 2.0", "0 0 3.0 4.0\n1 0 -1.0 0.5\n1 0 2.0 2.0");
  EXPECT_NE(error_of(t).find("point 1 has no observation"), std::string::npos);
}

TEST(BalIo, TrailingContent) {
  EXPECT_NE(error_of(std::string(kValid) + "7\n").find("unexpected content"), std::string::npos);
}

TEST(BalIo, LineNumberInMessages) {
  EXPECT_NE(error_of(replace(kValid, "0 1 3.0", "0 7 3.0")).find("line 3"), std::string::npos);
}

}  // namespace
}  // namespace lmhls::ba
