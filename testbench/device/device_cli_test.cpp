// The backend choice as a user makes it on the command line: --backend csim prints the F of the default
// path on the bundled match file and on the bundled image pair, with hw_model naming the top that ran;
// --backend xrt without a board, bad values, and `lmhls device` give one line and their exit codes.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <string>

#include "testbench/common/temp_dir.hpp"
#include "testbench/device/fake_xclbin.hpp"

namespace {

struct CliRun {
  int code;
  std::string out, err;
};

CliRun run(const std::string& args, const std::string& env = "") {
  const lmhls::test::TempDir dir("device_cli");
  const std::string out = dir / "out.txt", err = dir / "err.txt";
  const std::string cmd = env + " " + std::string(LMHLS_BINARY_DIR) + "/host/lmhls " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  return {WEXITSTATUS(status), slurp(out), slurp(err)};
}

const std::string kSource = LMHLS_SOURCE_DIR;

// F of the two runs entry by entry. The same top computes in both (see rfm_top_test.cpp for why they agree
// to rounding); the JSON prints 17 significant digits, so 1e-12 on a unit-norm F is a few roundings.
void expect_same_f(const nlohmann::json& a, const nlohmann::json& b) {
  ASSERT_EQ(a["F"].size(), 9u);
  for (int k = 0; k < 9; ++k) EXPECT_NEAR(a["F"][k].get<double>(), b["F"][k].get<double>(), 1e-12) << k;
}

// `args` with the default backend and with --backend csim: the same F, and csim's hw_model names the top.
nlohmann::json expect_csim_prints_the_default_f(const std::string& args) {
  const CliRun t = run(args), c = run(args + " --backend csim");
  EXPECT_EQ(t.code, 0) << t.err;
  EXPECT_EQ(c.code, 0) << c.err;
  if (t.code != 0 || c.code != 0) return {};
  const auto jt = nlohmann::json::parse(t.out), jc = nlohmann::json::parse(c.out);
  expect_same_f(jt, jc);
  EXPECT_EQ(jt["hw_model"]["backend"], "template");
  EXPECT_EQ(jc["hw_model"]["backend"], "csim");
  EXPECT_EQ(jc["hw_model"]["top"], "rfm_lm_stream_double_m1024");
  return jc;
}

TEST(DeviceCli, CsimOnTheSampleMatchesPrintsTheDefaultF) {
  const nlohmann::json c =
      expect_csim_prints_the_default_f("refine --matches " + kSource + "/data/sample_matches/matches_96.txt --json");
  ASSERT_FALSE(c.is_null());
  EXPECT_GT(c["hw_model"]["end_to_end_ms"].get<double>(), c["hw_model"]["latency_ms"].get<double>());
}

TEST(DeviceCli, CsimOnTheSamplePairPrintsTheDefaultF) {
  expect_csim_prints_the_default_f("refine " + kSource + "/data/sample_pair/left.png " + kSource +
                                   "/data/sample_pair/right.png --json");
}

TEST(DeviceCli, XrtWithoutABoardIsOneLineAndExitCodeEleven) {
  const std::string bin = kSource + "/data/sample_matches/matches_96.txt";  // any file: the device comes first
  const CliRun r = run("refine --matches " + bin + " --backend xrt --xclbin " + bin, "env -u XILINX_XRT");
  EXPECT_EQ(r.code, 11) << r.err;
  EXPECT_TRUE(r.out.empty()) << "no partial output: " << r.out;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
  EXPECT_NE(r.err.find("--backend xrt"), std::string::npos) << r.err;
}

TEST(DeviceCli, BadBackendValuesAreUsageErrors) {
  const std::string m = "refine --matches " + kSource + "/data/sample_matches/matches_96.txt";
  CliRun r = run(m + " --backend gpu");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--backend 'gpu'"), std::string::npos) << r.err;
  r = run(m + " --backend csim --xclbin k.xclbin");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--xclbin"), std::string::npos) << r.err;
}

TEST(DeviceCli, DeviceListsTheShippedTopsAndSaysWhatIsMissing) {
  const CliRun r = run("device", "env -u XILINX_XRT");
  EXPECT_EQ(r.code, 11) << r.out << r.err;
  for (const char* top : {"rfm_lm_seed_float_m1024", "rfm_lm_seed_double_m1024", "rfm_lm_stream_float_m1024",
                          "rfm_lm_stream_double_m1024", "sba_jacobian_float_c4096", "sba_jacobian_double_c4096",
                          "sba_camblocks_float_c4096", "sba_camblocks_double_c4096",
                          "sba_ptblocks_float_p4096", "sba_ptblocks_double_p4096",
                          "sba_vinv_float_p262144", "sba_vinv_double_p262144", "sba_yblocks_float_o262144", "sba_yblocks_double_o262144",
                          "sba_stile_ii4_float_c64", "sba_stile_ii13_double_c64", "sba_erhs_float_c4096",
                          "sba_erhs_double_c4096", "sba_backsub_float_p4096", "sba_backsub_double_p4096",
                          "sba_jacobian_ii8_double_c4096", "sba_stile_ii2_float_c64", "sba_stile_ii4_double_c64"})
    EXPECT_NE(r.out.find(top), std::string::npos) << r.out;
  // Whose design each top is of, from the list's parts column.
  const auto line_of = [&](const std::string& top) {
    const std::size_t at = r.out.find("  " + top + "  ");
    return at == std::string::npos ? std::string() : r.out.substr(at, r.out.find('\n', at) - at);
  };
  EXPECT_NE(line_of("sba_stile_ii13_double_c64").find("; design: kc705"), std::string::npos) << r.out;
  EXPECT_NE(line_of("sba_stile_ii4_double_c64").find("; design: u55c"), std::string::npos) << r.out;
  EXPECT_NE(line_of("sba_vinv_double_p262144").find("; designs: kc705, u55c"), std::string::npos) << r.out;
  const std::string said = r.out + r.err;
  EXPECT_NE(said.find("XRT"), std::string::npos) << said;
}

// `lmhls device --xclbin F` checks the file before looking for a card: the shipped tops it holds, and the
// arguments that share a buffer kept on the board in one bank each; a design linked with the records'
// writer and reader in two banks is refused in one line naming both.
TEST(DeviceCli, DeviceChecksAnXclbinsSharedBanksWithoutACard) {
  const lmhls::test::TempDir dir("device_cli_xclbin");
  const std::string bin = dir / "lmhls.xclbin";
  lmhls::test::FakeXclbin x;
  x.banks = {{"DDR[0]", 1 << 20}, {"DDR[1]", 1 << 20}};
  x.kernels = {{"sba_jacobian_float_c4096", {{"m", false, 0}, {"jac", true, 1}}},
               {"sba_camblocks_float_c4096", {{"m", false, 0}, {"obs_count", true, 0}, {"jac", true, 1}}}};
  lmhls::test::write_fake_xclbin(bin, x);
  CliRun r = run("device --xclbin " + bin, "env -u XILINX_XRT");
  if (r.out.find("this build has no XRT backend") != std::string::npos || r.err.find("no XRT backend") != std::string::npos)
    GTEST_SKIP() << "this build has no XRT backend";
  EXPECT_EQ(r.code, 11) << r.out << r.err;  // no card here
  EXPECT_NE(r.out.find("sba_jacobian_float_c4096 sba_camblocks_float_c4096"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("in one bank each (1 pair)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("every kernel's arguments are on banks of their own, as the --part u55c model assumes"),
            std::string::npos)
      << r.out;
  x.kernels[1].args[2].bank = 0;
  lmhls::test::write_fake_xclbin(bin, x);
  r = run("device --xclbin " + bin, "env -u XILINX_XRT");
  EXPECT_EQ(r.code, 11) << r.out << r.err;
  EXPECT_NE(r.err.find("sba_camblocks_float_c4096.jac reads the Jacobian records sba_jacobian_float_c4096.jac leaves on "
                       "the board, but " + bin + " connects them to banks DDR[1] and DDR[0]"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.out.find("in one bank each"), std::string::npos) << r.out;
}

// Two bundles of one top on one bank: the design runs, but slower than the --part u55c model prices it
// (each bundle a channel of its own); `lmhls device --xclbin` says which, and fails nothing for it.
TEST(DeviceCli, DeviceNamesTheArgumentsOfATopThatShareABank) {
  const lmhls::test::TempDir dir("device_cli_channels");
  const std::string bin = dir / "lmhls.xclbin";
  lmhls::test::FakeXclbin x;
  x.banks = {{"HBM[0]", 1 << 19}, {"HBM[1]", 1 << 19}, {"HBM[16]", 1 << 19}};
  x.kernels = {{"sba_vinv_double_p262144", {{"n", false, 0}, {"vstar", true, 2}, {"vinv", true, 2}}},
               {"sba_yblocks_double_o262144", {{"obs_point", true, 0}, {"w", true, 1}}}};
  lmhls::test::write_fake_xclbin(bin, x);
  const CliRun r = run("device --xclbin " + bin, "env -u XILINX_XRT");
  if (r.out.find("this build has no XRT backend") != std::string::npos || r.err.find("no XRT backend") != std::string::npos)
    GTEST_SKIP() << "this build has no XRT backend";
  EXPECT_EQ(r.code, 11) << r.out << r.err;  // no card here
  EXPECT_NE(r.out.find("sba_vinv_double_p262144 connects vstar vinv to one bank, HBM[16]: they share its bandwidth"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("sba_yblocks_double_o262144 connects"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("as the --part u55c model assumes"), std::string::npos) << r.out;
}

}  // namespace
