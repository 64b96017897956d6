// Every error path of the CLI the README promises: the exit code of its class, exactly one line on stderr,
// and that line names the input (the file, the option and its value, or the output path). Complements the
// per-area CLI tests, which check the parser classes one by one.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "host/ba/bal_problem.hpp"
#include "host/ba/synthetic.hpp"
#include "testbench/reliability/cli_run.hpp"

namespace lmhls::test {
namespace {

std::string sample_matches() { return std::string(LMHLS_SOURCE_DIR) + "/data/sample_matches/matches_96.txt"; }

// Checks code, one line naming every `needles` entry, and a terminal-safe message.
void expect_error(const CliResult& r, int code, std::initializer_list<std::string> needles, const std::string& what) {
  EXPECT_EQ(r.code, code) << what << "\nstderr: " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << ": not one line: " << r.err;
  EXPECT_EQ(r.err.rfind("lmhls: ", 0), 0u) << what << ": " << r.err;
  for (const std::string& n : needles) EXPECT_NE(r.err.find(n), std::string::npos) << what << ": no '" << n << "' in " << r.err;
  EXPECT_TRUE(terminal_safe(r.err)) << what << ": raw control bytes in the message";
}

class ErrorPaths : public ::testing::Test {
 protected:
  TempDir dir_{"error_paths"};
  CliResult run(const std::string& args) { return run_cli(args, dir_); }
  std::string file(const std::string& name, const std::string& text) {
    const std::string p = dir_ / name;
    write_text(p, text);
    return p;
  }
  std::string problem() {
    ba::SyntheticOptions o;
    o.cameras = 4;
    o.points = 40;
    o.seed = 3;
    const std::string p = dir_ / "problem.bal";
    ba::write_bal(p, ba::make_synthetic(o).initial);
    return p;
  }
};

// --- refine --matches -------------------------------------------------------------------------------

TEST_F(ErrorPaths, RefineBinaryFileIsEscaped) {
  static const char kBytes[] = "\x7f" "ELF\x01\x02\x1b[31m\x00\x00\x9f\xff\xfe\x00\x01\x02 9 9 9\n";
  const std::string bytes(kBytes, sizeof kBytes - 1);  // with its NUL bytes
  const std::string bin = file("binary.txt", bytes);
  const CliResult r = run("refine --matches " + bin);
  expect_error(r, 4, {bin + ":1:", "is not a number", "\\x7FELF", "\\x1B[31m"}, "binary match file");
}

TEST_F(ErrorPaths, RefineDirectoryIsNamedAsSuch) {
  expect_error(run("refine --matches " + dir_.str()), 3, {dir_.str() + ": is a directory"}, "directory as --matches");
  expect_error(run("refine --matches " + sample_matches() + " --init " + dir_.str()), 3,
               {dir_.str() + ": is a directory"}, "directory as --init");
}

TEST_F(ErrorPaths, PairsListDirectoryAndEmpty) {
  expect_error(run("refine --pairs " + dir_.str()), 3, {dir_.str() + ": is a directory (expected the pairs list)"},
               "directory as --pairs");
  const std::string empty = file("empty.txt", "# nothing\n\n");
  expect_error(run("refine --pairs " + empty), 4, {empty + ": no image pair listed"}, "empty list");
}

TEST_F(ErrorPaths, RefineTooFewAndDegenerateNameTheFile) {
  std::string seven;
  for (int i = 0; i < 7; ++i) seven += std::to_string(i) + " " + std::to_string(i * i % 5) + " 1 " + std::to_string(i) + "\n";
  const std::string few = file("seven.txt", seven);
  expect_error(run("refine --matches " + few), 5, {few + ": 7 matches"}, "7 matches");

  std::string line;  // image 1 on the line y = 2x + 1
  for (int i = 0; i < 20; ++i)
    line += std::to_string(i) + " " + std::to_string(2 * i + 1) + " " + std::to_string(i * 7 % 11) + " " +
            std::to_string(i * i % 13) + "\n";
  const std::string collinear = file("collinear.txt", line);
  expect_error(run("refine --matches " + collinear), 6, {collinear + ": the points in image 1 are collinear"},
               "collinear");
  // The same through --init: the kernel wrapper normalises too.
  expect_error(run("refine --matches " + collinear + " --init " + file("I.txt", "1 0 0\n0 1 0\n0 0 1\n")), 6,
               {collinear + ":", "collinear"}, "collinear with --init");

  std::string same;
  for (int i = 0; i < 20; ++i) same += std::to_string(i % 4) + " " + std::to_string(i % 3) + " 7 7\n";
  const std::string coincide = file("coincide.txt", same);
  expect_error(run("refine --matches " + coincide), 6, {coincide + ": all points in image 2 coincide"}, "coincide");

  // Eight matches repeated: only 4 distinct, so a family of F fits them (8-point degenerate).
  std::string rep;
  for (int i = 0; i < 12; ++i) {
    const int k = i % 4;
    rep += std::to_string(10 + 37 * k) + " " + std::to_string(5 + 11 * k * k) + " " + std::to_string(3 + 29 * k) +
           " " + std::to_string(40 - 7 * k * k) + "\n";
  }
  const std::string repeated = file("repeated.txt", rep);
  expect_error(run("refine --matches " + repeated), 6, {repeated + ": the matches do not determine F"}, "repeated");
}

// Exit 1 without a test switch: an initial F whose epipolar lines are all the line at infinity,
// F = e3 e3^T, so l2 = F m1 = (0, 0, 1) for every match. The symmetric residual divides by l2's first two
// components (|r| sqrt(1/n1 + 1/n2), n2 = 0), the kernel evaluates an infinite cost at iteration 0 and
// reports non_finite_input; there is nothing to refine. Both architectures and precisions take this path.
TEST_F(ErrorPaths, RefineKernelFailureExitsOne) {
  const std::string init = file("line_at_infinity.txt", "0 0 0\n0 0 0\n0 0 1\n");
  for (const char* arch : {"seed", "stream"})
    for (const char* precision : {"double", "float"}) {
      const std::string out = dir_ / "F.txt";
      const CliResult r = run("refine --matches " + sample_matches() + " --init " + init + " --arch " + arch +
                              " --precision " + precision + " --out " + out);
      expect_error(r, 1, {sample_matches() + ":", "non_finite"}, std::string(arch) + "/" + precision);
      EXPECT_FALSE(std::filesystem::exists(out)) << "no result file from a failed kernel";
    }
}

TEST_F(ErrorPaths, RefineParseErrorsAreOneLineUsage) {
  expect_error(run("refine --matches " + sample_matches() + " --max-iterations many"), 2, {"--max-iterations", "many"},
               "non-number option");
  expect_error(run("refine --matches " + sample_matches() + " --no-such-option"), 2, {"--no-such-option"},
               "unknown option");
  const CliResult r = run("refine --matches " + sample_matches() + " --loss \"$(printf '\\033[2Jbad')\"");
  expect_error(r, 2, {"--loss: '\\x1B[2Jbad'"}, "escape sequence in an option value");
}

// --- ba -------------------------------------------------------------------------------------------

TEST_F(ErrorPaths, BaBadOptionsNameTheOption) {
  const std::string p = problem();
  expect_error(run("ba " + p + " --solver magic"), 2, {"--solver", "magic"}, "solver");
  expect_error(run("ba " + p + " --precision half"), 2, {"--precision", "half"}, "precision");
  expect_error(run("ba " + p + " --jacobian exact"), 2, {"--jacobian", "exact"}, "jacobian");
  expect_error(run("ba " + p + " --max-iterations -1"), 2, {"--max-iterations", "-1"}, "negative iterations");
  expect_error(run("ba " + p + " --max-iterations lots"), 2, {"--max-iterations", "lots"}, "non-number");
  expect_error(run("ba"), 2, {"BAL problem file"}, "no file");
}

TEST_F(ErrorPaths, BaMalformedMissingAndDirectory) {
  const std::string absurd = file("absurd.bal", "3 5 1000000\n0 0 1 2\n");
  expect_error(run("ba " + absurd), 4, {absurd + ":", "more than the"}, "absurd header");
  const std::string word = file("word.bal",
                                "2 2 4\n0 0 one -2.5\n0 1 3.0 4.0\n1 0 -1.0 0.5\n1 1 2.0 2.0\n"
                                "0.01\n0.02\n0.03\n0.1\n0.2\n-5\n500\n0.001\n0.0001\n"
                                "-0.01\n0.02\n-0.03\n-0.1\n0.2\n-5\n510\n0.002\n0.0002\n"
                                "0.1 0.2 0.3\n-0.1 -0.2 0.4\n");
  expect_error(run("ba " + word), 4, {word + ": line 2", "'one'"}, "non-number");
  std::string bytes = "\x01\x02\x03\xc3\x28\xe2\x82\xac x";
  const std::string bin = file("binary.bal", bytes);
  expect_error(run("ba " + bin), 4, {bin + ": line 1", "\\x01\\x02\\x03\\xC3(\xe2\x82\xac'"}, "binary: escaped, valid UTF-8 kept");
  const std::string missing = dir_ / "absent.bal";
  expect_error(run("ba " + missing), 3, {missing + ": cannot open BAL file: no such file"}, "missing");
  expect_error(run("ba " + dir_.str()), 3, {dir_.str() + ": is a directory"}, "directory");
}

TEST_F(ErrorPaths, BaUnwritableOutput) {
  const std::string p = problem();
  const std::string nodir = dir_ / "no/such/dir/out.bal";
  CliResult r = run("ba " + p + " --quiet --out " + nodir);
  expect_error(r, 7, {nodir, "does not exist"}, "missing output directory");
  EXPECT_TRUE(r.out.empty()) << "must fail before adjusting";
  r = run("ba " + p + " --quiet --out " + dir_.str());
  expect_error(r, 7, {dir_.str() + ": is a directory"}, "output is a directory");
}

// Exit 1 without a test switch: a point exactly at a camera centre. BAL's projection is
// P = R X + t, p = -P / P_z; with R = I, t = 0 and X = 0 the division is 0/0, the initial cost is NaN and
// the adjuster stops with status non_finite before its first iteration.
TEST_F(ErrorPaths, BaKernelFailureExitsOne) {
  const std::string centre = file("centre.bal",
                                  "1 2 2\n0 0 10 10\n0 1 -5 3\n"
                                  "0 0 0 0 0 0 500 0 0\n"
                                  "0 0 0\n1 2 -10\n");
  const std::string out = dir_ / "refined.bal";
  const CliResult r = run("ba " + centre + " --quiet --out " + out);
  expect_error(r, 1, {centre + ": the cost at the initial parameters is not finite", out + " not written"}, "nan cost");
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Exit 1 from a value finite in the file but not in the working precision (fuzz_ba_kernel's finding,
// fuzz/regressions/ba_kernel/float_overflowing_translation.bin): a camera translation of 1e159 is inf in
// float. Its t_z = inf projects every point to 0, a finite cost, so the adjuster used to run, report
// max_iterations and write a BAL file with "inf" that read_bal refuses. It is now refused before the first
// cost, naming the value; the same file adjusts in double.
TEST_F(ErrorPaths, BaValueBeyondFloatRangeExitsOne) {
  const std::string huge = file("huge.bal",
                                "1 2 2\n0 0 10 10\n0 1 -5 3\n"
                                "0 0 0 0 0 1e159 500 0 0\n"
                                "0 0 -10\n1 2 -10\n");
  const std::string out = dir_ / "refined.bal";
  const CliResult r = run("ba " + huge + " --quiet --precision float --out " + out);
  expect_error(r, 1, {huge + ": camera 0 parameter 5 is 1e+159, beyond float range; nothing adjusted", out + " not written"},
               "float overflow");
  EXPECT_FALSE(std::filesystem::exists(out));
  const CliResult d = run("ba " + huge + " --quiet --out " + out);
  EXPECT_EQ(d.code, 0) << d.err;
  EXPECT_TRUE(std::filesystem::exists(out));
}

// A float run on values float cannot evaluate faithfully (a rotation of 1.1e16 rad, off by ~1e9 rad in
// float): float's steps lowered the float cost 16x while the double cost of the result is 3e23, against
// 3.2e14 at the start (fuzz/regressions/ba_kernel/float_unfaithful_after_steps_2.bin, written out as BAL).
// The adjuster returns the start, says so in one warning line, and exits 0; in double nothing is said.
TEST_F(ErrorPaths, BaFloatUnfaithfulReturnsStart) {
  const std::string bal = std::string(LMHLS_SOURCE_DIR) + "/testbench/reliability/data/float_unfaithful.bal";
  const std::string out = dir_ / "refined.bal";
  const CliResult r = run("ba " + bal + " --quiet --precision float --max-iterations 3 --out " + out);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("lmhls: " + bal + ": warning: float cannot evaluate this problem's cost faithfully", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("the start is returned (use --precision double)"), std::string::npos) << r.err;
  const auto line_after = [&](const std::string& key) {
    const std::size_t k = r.out.find(key);
    return k == std::string::npos ? std::string("missing") : r.out.substr(k + key.size(), r.out.find('\n', k) - k - key.size());
  };
  EXPECT_EQ(line_after("initial cost: "), line_after("final cost: ")) << r.out;
  // The written problem is the start in float: its cost (a double run of 0 iterations) is the initial one.
  const CliResult w = run("ba " + out + " --quiet --max-iterations 0");
  EXPECT_EQ(w.code, 0) << w.err;
  EXPECT_NE(w.out.find("initial cost: " + line_after("initial cost: ")), std::string::npos) << w.out;
  const CliResult d = run("ba " + bal + " --quiet --max-iterations 3");
  EXPECT_EQ(d.code, 0) << d.err;
  EXPECT_EQ(d.err, "");
}

// File names need not be UTF-8 (Latin-1 names are common on Linux). JSON output used to throw on them:
// `refine --pairs` with --jobs 2 aborted (std::terminate in a worker thread; found by fuzz_pairs_list,
// fuzz/regressions/pairs_list/), and `refine --json` / `ba --json` exited 1 with an internal error.
TEST_F(ErrorPaths, NonUtf8PathsInJson) {
  const std::string list = file("list.txt", "a\xff.png b.png\nc.png d.png\n");
  for (const char* jobs : {"1", "2"}) {
    const CliResult r = run("refine --pairs " + list + " --jobs " + jobs);
    EXPECT_EQ(r.code, 8) << r.err;
    std::istringstream lines(r.out);
    int n = 0;
    for (std::string line; std::getline(lines, line); ++n) {
      const nlohmann::json j = nlohmann::json::parse(line);
      EXPECT_EQ(j["exit_code"], 3) << line;
    }
    EXPECT_EQ(n, 2) << r.out;
  }
  const std::string matches = dir_ / "matches_\xe9t\xe9.txt";  // Latin-1 "été"
  write_text(matches, read_text(sample_matches()));
  CliResult r = run("refine --matches '" + matches + "' --json");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "converged");
  const std::string bal = dir_ / "probl\xe8me.bal";
  ba::SyntheticOptions small;
  small.cameras = 4;
  small.points = 40;
  ba::write_bal(bal, ba::make_synthetic(small).initial);
  r = run("ba '" + bal + "' --json --quiet --max-iterations 2");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out).contains("final_cost"));
}

// Text that a terminal would act on, in a file's content and in the names of files and folders: C1 controls
// (U+009B is CSI: "<CSI>2J" clears the screen), bidirectional overrides (U+202E shows the rest reversed)
// and isolates reach stderr escaped, in every reader's message.
TEST_F(ErrorPaths, TerminalControlsInInputAreEscaped) {
  const std::string csi = file("csi.txt", "\xc2\x9b" "2J\xc2\x9b" "31m 1 2 3\n");
  expect_error(run("refine --matches " + csi), 4, {csi + ":1:", "'\\u009B2J\\u009B31m' is not a number"},
               "C1 controls in a match file");
  const std::string reversed = file("gpj.\xe2\x80\xae" "matches.txt", "1 2 3\n");
  expect_error(run("refine --matches '" + reversed + "'"), 4, {"gpj.\\u202Ematches.txt:1:"}, "override in a file name");
  const std::string isolate = dir_ / "db\xe2\x81\xa6\xc2\x9b.db";
  expect_error(run("colmap verify --database '" + isolate + "'"), 3, {"db\\u2066\\u009B.db: no such file"},
               "isolate and CSI in a database path");
  const std::string model = dir_ / "model\x1b[2J\xc2\x85";
  expect_error(run("ba --colmap-model '" + model + "'"), 3, {"model\\x1B[2J\\u0085: not a folder"},
               "ESC and NEL in a model folder");
  const std::string list = file("pairs\xc2\x9b.txt", "# no pair\n");
  expect_error(run("refine --pairs '" + list + "'"), 4, {"pairs\\u009B.txt: no image pair listed"}, "CSI in a pairs list name");
}

}  // namespace
}  // namespace lmhls::test
