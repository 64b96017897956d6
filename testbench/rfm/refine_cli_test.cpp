// `lmhls refine --matches` as a user runs it: JSON fields, both precisions, and every bad-input class of
// the parser with its one-line message and exit code.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "testbench/common/temp_dir.hpp"

namespace {
namespace fs = std::filesystem;

struct CliRun {
  int code;
  std::string out, err;
};

// ctest runs each test case in its own process: one scratch folder per test, removed when it ends.
const lmhls::test::TempDir& scratch() {
  static const lmhls::test::TempDir dir("refine_cli");
  return dir;
}

CliRun run(const std::string& args) {
  const std::string out = scratch() / "out.txt", err = scratch() / "err.txt";
  const std::string cmd = std::string(LMHLS_BINARY_DIR) + "/host/lmhls " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  return {WEXITSTATUS(status), slurp(out), slurp(err)};
}

std::string write_temp(const std::string& name, const std::string& content) {
  const std::string p = scratch() / name;
  std::ofstream(p) << content;
  return p;
}

std::string sample() { return std::string(LMHLS_SOURCE_DIR) + "/data/sample_matches/matches_96.txt"; }

TEST(RefineCli, JsonInBothPrecisionsAndArchitectures) {
  for (const char* precision : {"double", "float"})
    for (const char* arch : {"seed", "stream"}) {
      const CliRun r = run("refine --matches " + sample() + " --json --precision " + precision + " --arch " + arch);
      ASSERT_EQ(r.code, 0) << r.err;
      const auto j = nlohmann::json::parse(r.out);
      ASSERT_EQ(j["F"].size(), 9u);
      double norm2 = 0, largest = 0;
      for (double v : j["F"]) {
        norm2 += v * v;
        if (std::abs(v) > std::abs(largest)) largest = v;
      }
      EXPECT_NEAR(norm2, 1.0, 1e-12);
      EXPECT_GT(largest, 0);
      EXPECT_LE(j["rank2_ratio"].template get<double>(), std::string(precision) == "double" ? 1e-10 : 1e-6);
      EXPECT_EQ(j["status"], "converged");
      EXPECT_EQ(j["matches"], 96);
      EXPECT_EQ(j["precision"], precision);
      EXPECT_LE(j["rms_final_px"].template get<double>(), j["rms_initial_px"].template get<double>());
      EXPECT_EQ(j["iterations"]["total"].get<int>(),
                j["iterations"]["case1"].get<int>() + j["iterations"]["case2"].get<int>());
      EXPECT_GT(j["hw_model"]["cycles"].get<long>(), 0);
      EXPECT_EQ(j["hw_model"]["arch"], arch);
    }
}

TEST(RefineCli, OutFileAndInit) {
  const std::string out = scratch() / "F.txt";
  fs::remove(out);
  CliRun r = run("refine --matches " + sample() + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out));
  r = run("refine --matches " + sample() + " --init " + out + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["init"], out);
  fs::remove(out);
}

void expect_error(const std::string& args, int code, const std::string& needle) {
  const CliRun r = run(args);
  EXPECT_EQ(r.code, code) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\nstderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(RefineCli, BadInputs) {
  expect_error("refine --matches /nonexistent/m.txt", 3, "/nonexistent/m.txt: cannot open");
  const std::string bad_line = write_temp("bad.txt", "# header\n1 2 3 4\n1 2 x 4\n");
  expect_error("refine --matches " + bad_line, 4, bad_line + ":3: 'x' is not a number");
  const std::string three = write_temp("three.txt", "1 2 3 4\n1 2 3\n");
  expect_error("refine --matches " + three, 4, three + ":2: expected 4 numbers");
  const std::string nan = write_temp("nan.txt", "1 2 3 4\nnan 2 3 4\n");
  expect_error("refine --matches " + nan, 4, nan + ":2: non-finite");
  std::string few;
  for (int i = 0; i < 7; ++i) few += std::to_string(i * 13 % 7) + " " + std::to_string(i) + " 1 " + std::to_string(i * i) + "\n";
  const std::string few_path = write_temp("few.txt", few);
  expect_error("refine --matches " + few_path, 5, "7 matches, at least 8");
  std::string line;
  for (int i = 0; i < 20; ++i) line += std::to_string(i) + " " + std::to_string(2 * i + 1) + " " + std::to_string(i * 7 % 11) + " " + std::to_string(i * i % 13) + "\n";
  expect_error("refine --matches " + write_temp("line.txt", line), 6, "image 1 are collinear");
  std::string same;
  for (int i = 0; i < 20; ++i) same += "5 5 " + std::to_string(i) + " " + std::to_string(i * i % 13) + "\n";
  expect_error("refine --matches " + write_temp("same.txt", same), 6, "all points in image 1 coincide");
  expect_error("refine --matches " + sample() + " --init " + write_temp("init8.txt", "1 2 3 4 5 6 7 8\n"), 4,
               "expected 9 numbers");
  expect_error("refine --matches " + sample() + " --init " + write_temp("initnan.txt", "1 2 3 4 5 6 7 8 inf\n"), 4,
               "non-finite");
  expect_error("refine --matches " + sample() + " --arch gpu", 2, "--arch: 'gpu'");
  expect_error("refine --matches " + sample() + " --out /nonexistent/dir/F.txt", 7, "/nonexistent/dir/F.txt");
}

}  // namespace
