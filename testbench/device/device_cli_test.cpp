// The backend choice as a user makes it on the command line: --backend csim prints the F of the default
// path on the bundled match file and on the bundled image pair, with hw_model naming the top that ran;
// --backend xrt without a board, bad values, and `lmhls device` give one line and their exit codes.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "testbench/common/temp_dir.hpp"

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
                          "sba_erhs_double_c4096", "sba_backsub_float_p4096", "sba_backsub_double_p4096"})
    EXPECT_NE(r.out.find(top), std::string::npos) << r.out;
  const std::string said = r.out + r.err;
  EXPECT_NE(said.find("XRT"), std::string::npos) << said;
}

}  // namespace
