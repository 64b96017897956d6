// `lmhls ba` end to end: runs the built binary (LMHLS_BINARY_DIR/host/lmhls, or $LMHLS_BINARY if set).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

#include "host/ba/bal_problem.hpp"
#include "host/ba/synthetic.hpp"
#include "testbench/common/temp_dir.hpp"

namespace lmhls::ba {
namespace {

std::string binary() {
  const char* env = std::getenv("LMHLS_BINARY");
  return env ? env : std::string(LMHLS_BINARY_DIR) + "/host/lmhls";
}

struct CliRun {
  int code;
  std::string out, err;
};

// ctest runs each test case as its own process, possibly in parallel: one private scratch folder per
// process, removed (with anything a failed test left in it) when the process ends.
std::string temp_path(const std::string& name) {
  static const lmhls::test::TempDir dir("ba_cli");
  return dir / name;
}

CliRun run_cli(const std::string& args) {
  const std::string out = temp_path("stdout"), err = temp_path("stderr");
  const std::string cmd = binary() + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

class BaCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SyntheticOptions o;
    o.cameras = 6;
    o.points = 150;
    o.seed = 11;
    problem_path = temp_path("problem.bal");
    write_bal(problem_path, make_synthetic(o).initial);
  }
  static void TearDownTestSuite() { std::remove(problem_path.c_str()); }
  static std::string problem_path;
};
std::string BaCli::problem_path;

TEST_F(BaCli, BinaryExists) {
  std::ifstream f(binary());
  ASSERT_TRUE(f.good()) << binary() << " was not built";
}

TEST_F(BaCli, JsonResultAndRefinedFile) {
  const std::string refined = temp_path("refined.bal");
  std::remove(refined.c_str());
  const CliRun r = run_cli("ba " + problem_path + " --json --out " + refined);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"cameras", "points", "observations", "initial_cost", "final_cost", "iterations", "status",
                          "time_s", "time_per_iteration_s", "hw_model"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["cameras"], 6);
  EXPECT_EQ(j["points"], 150);
  EXPECT_LT(j["final_cost"].get<double>(), j["initial_cost"].get<double>() / 5);
  EXPECT_EQ(j["status"].get<std::string>().rfind("converged", 0), 0u) << j["status"];
  EXPECT_TRUE(j["hw_model"]["per_iteration"].contains("s_tiles"));
  EXPECT_TRUE(j["solver"] == "dense" || j["solver"] == "sparse") << j["solver"];  // auto, resolved
  EXPECT_GT(j["hw_model"]["s_engine"]["mac_utilisation"].get<double>(), 0.0);
  // No design moves fewer bytes than the bound (sba::s_tile_dram_lower_bound): the engine's ratio is >= 1.
  EXPECT_GT(j["hw_model"]["s_engine"]["dram_lower_bound_bytes"].get<long>(), 0);
  EXPECT_GE(j["hw_model"]["s_engine"]["dram_bytes_over_bound"].get<double>(), 1.0);
  // The cost after every step, as the log prints it: one per iteration, the last the final cost (which is
  // the refined problem's cost evaluated afresh, the same squares summed in another order: equal to a few
  // units of the last place).
  ASSERT_EQ(j["cost_per_iteration"].size(), j["iterations"].get<std::size_t>());
  EXPECT_NEAR(j["cost_per_iteration"].back().get<double>(), j["final_cost"].get<double>(),
              1e-13 * j["final_cost"].get<double>());
  // The log goes to stderr with --json.
  EXPECT_NE(r.err.find("iter"), std::string::npos);
  // The refined problem is the adjusted one: its cost is the reported final cost.
  const BalProblem p = read_bal(refined);
  EXPECT_NEAR(bal_cost(p), j["final_cost"].get<double>(), 1e-9 * j["final_cost"].get<double>());
  std::remove(refined.c_str());
}

TEST_F(BaCli, TextLogSparseAndFloat) {
  const CliRun r = run_cli("ba " + problem_path + " --solver sparse --precision float --max-iterations 5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("iter      cost"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("final cost:"), std::string::npos);
  EXPECT_NE(r.out.find("solver sparse, float"), std::string::npos);
}

TEST_F(BaCli, KernelSolverGivesTheDenseResult) {
  const CliRun k = run_cli("ba " + problem_path + " --solver kernel --json --quiet");
  const CliRun d = run_cli("ba " + problem_path + " --solver dense --json --quiet");
  ASSERT_EQ(k.code, 0) << k.err;
  ASSERT_EQ(d.code, 0) << d.err;
  const auto jk = nlohmann::json::parse(k.out), jd = nlohmann::json::parse(d.out);
  EXPECT_EQ(jk["solver"], "kernel");
  // Same kernels, two Cholesky implementations: the same path up to rounding.
  EXPECT_NEAR(jk["final_cost"].get<double>(), jd["final_cost"].get<double>(), 1e-9 * jd["final_cost"].get<double>());
  EXPECT_EQ(jk["iterations"], jd["iterations"]);
}

TEST_F(BaCli, PcgSolverReportsIterationsReasonAndMemory) {
  const CliRun p = run_cli("ba " + problem_path + " --solver pcg --pcg-tolerance 1e-3 --json");
  const CliRun d = run_cli("ba " + problem_path + " --solver dense --json --quiet");
  ASSERT_EQ(p.code, 0) << p.err;
  ASSERT_EQ(d.code, 0) << d.err;
  const auto jp = nlohmann::json::parse(p.out), jd = nlohmann::json::parse(d.out);
  EXPECT_EQ(jp["solver"], "pcg");
  EXPECT_EQ(jp["solver_reason"], "requested");
  EXPECT_GT(jp["linear_iterations"].get<long>(), 0);
  EXPECT_GT(jp["peak_rss_mb"].get<double>(), 1.0);
  EXPECT_NE(p.err.find(" cg "), std::string::npos) << "CG iterations in the log";
  EXPECT_NE(p.err.find("reduced solve: pcg (requested)"), std::string::npos) << p.err;
  // Inexact steps (relative residual 1e-3) end at the dense optimum to the function tolerance.
  EXPECT_NEAR(jp["final_cost"].get<double>(), jd["final_cost"].get<double>(), 1e-5 * jd["final_cost"].get<double>());
  const CliRun a = run_cli("ba " + problem_path + " --max-iterations 1");
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_NE(a.out.find("reduced solve: dense (auto: dense:"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("peak memory:"), std::string::npos) << a.out;
}

// The matrix-free solve: named in the JSON, the same optimum as the tile PCG to its forcing tolerance, the
// hardware model said to price the explicit design; with the S-tile top, one usage line (it forms no tiles).
TEST_F(BaCli, MatrixFreeSolverReportsItsModelAndRefusesTheSTileTop) {
  const CliRun f = run_cli("ba " + problem_path + " --solver matrix-free --json");
  const CliRun p = run_cli("ba " + problem_path + " --solver pcg --json --quiet");
  ASSERT_EQ(f.code, 0) << f.err;
  ASSERT_EQ(p.code, 0) << p.err;
  const auto jf = nlohmann::json::parse(f.out), jp = nlohmann::json::parse(p.out);
  EXPECT_EQ(jf["solver"], "matrix-free");
  EXPECT_EQ(jf["linear_iterations"], jp["linear_iterations"]);
  EXPECT_NEAR(jf["final_cost"].get<double>(), jp["final_cost"].get<double>(), 1e-9 * jp["final_cost"].get<double>());
  EXPECT_EQ(jf["host_step_time_s"]["s_tiles"], 0.0) << "no S tiles formed";
  EXPECT_NE(jf["hw_model"]["note"].get<std::string>().find("the host solved matrix-free"), std::string::npos)
      << jf["hw_model"]["note"];
  // The PCG model of the run: set-up, then per CG iteration plus one residual replacement per 10.
  const auto& m = jp["hw_model"]["s_solve_model"];
  ASSERT_EQ(m["kind"], "pcg") << m;
  const auto& pcg = m["pcg"];
  EXPECT_EQ(pcg["residual_reset_period"], 10);
  const double k = m["cg_iterations_per_step"].get<double>();
  const double expected = pcg["setup_per_solve"]["cycles"].get<double>() +
                          k * (pcg["per_cg_iteration"]["cycles"].get<double>() +
                               pcg["residual_reset"]["cycles"].get<double>() / 10.0);
  EXPECT_NEAR(pcg["solve_cycles"].get<double>(), expected, 1.0);
  EXPECT_GT(pcg["residual_reset"]["cycles"].get<double>(), pcg["per_cg_iteration"]["product"]["cycles"].get<double>());
  const CliRun c = run_cli("ba " + problem_path + " --solver matrix-free --backend csim");
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find("--solver matrix-free forms no S tiles"), std::string::npos) << c.err;
  EXPECT_EQ(c.err.find('\n'), c.err.size() - 1) << "one line";
  // Central differences have no top: refused by the option check, before anything is read or printed.
  const CliRun fd = run_cli("ba " + problem_path + " --jacobian fd --backend csim");
  EXPECT_EQ(fd.code, 2);
  EXPECT_NE(fd.err.find("--jacobian fd has no shipped top"), std::string::npos) << fd.err;
  EXPECT_EQ(fd.err.find('\n'), fd.err.size() - 1) << "one line";
  EXPECT_TRUE(fd.out.empty()) << fd.out;
}

TEST_F(BaCli, RobustLossInJsonAndLog) {
  const CliRun r = run_cli("ba " + problem_path + " --loss cauchy --loss-scale 2 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["loss"], "cauchy");
  EXPECT_EQ(j["loss_scale_px"], 2.0);
  EXPECT_NE(r.err.find("cauchy loss (scale 2 px)"), std::string::npos) << r.err;
  // The robust objective is below the squared one for the same residuals (log(1 + u) < u).
  const CliRun plain = run_cli("ba " + problem_path + " --max-iterations 0 --json --quiet");
  EXPECT_LT(j["initial_cost"].get<double>(), nlohmann::json::parse(plain.out)["initial_cost"].get<double>());
}

TEST_F(BaCli, MissingFile) {
  const CliRun r = run_cli("ba /nonexistent/problem.bal");
  EXPECT_EQ(r.code, 3);
  EXPECT_EQ(r.err, "lmhls: /nonexistent/problem.bal: cannot open BAL file: no such file\n");
}

TEST_F(BaCli, MalformedFile) {
  const std::string bad = temp_path("bad.bal");
  {
    std::ofstream f(bad);
    f << "3 5 1000000\n0 0 1 2\n";
  }
  const CliRun r = run_cli("ba " + bad);
  EXPECT_EQ(r.code, 4);
  EXPECT_NE(r.err.find("more than the"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line";
  std::remove(bad.c_str());
}

TEST_F(BaCli, BadOptions) {
  EXPECT_EQ(run_cli("ba " + problem_path + " --solver magic").code, 2);
  EXPECT_EQ(run_cli("ba " + problem_path + " --precision half").code, 2);
  EXPECT_EQ(run_cli("ba " + problem_path + " --max-iterations -1").code, 2);
  EXPECT_EQ(run_cli("ba " + problem_path + " --solver pcg --pcg-tolerance 0").code, 2);
  EXPECT_EQ(run_cli("ba " + problem_path + " --solver pcg --pcg-tolerance 1.5").code, 2);
  EXPECT_EQ(run_cli("ba " + problem_path + " --solver pcg --pcg-max-iterations 0").code, 2);
  EXPECT_EQ(run_cli("ba " + problem_path + " --loss tukey").code, 2);
  EXPECT_EQ(run_cli("ba " + problem_path + " --loss huber --loss-scale 0").code, 2);
  EXPECT_EQ(run_cli("ba").code, 2);
}

TEST_F(BaCli, UnwritableOutputFailsBeforeRunning) {
  const CliRun r = run_cli("ba " + problem_path + " --out /nonexistent-dir/refined.bal");
  EXPECT_EQ(r.code, 7);
  EXPECT_EQ(r.out.find("iter"), std::string::npos) << "must fail before iterating";
}

}  // namespace
}  // namespace lmhls::ba
