// Two processes writing the same --out path at the same time leave one complete result, never a mix:
// each writes its own temporary file (named with its process id) next to the target and renames it over
// the target in one step (host/common/atomic_file.cpp), and rename(2) is atomic on one file system.
// Checked for `refine --out` (F, 3 lines) and `ba --out` (a BAL problem of a few hundred lines): after
// both finish the file is byte-identical to one of the two results written alone, and no temporary is
// left. Repeated, so the two writes overlap in different ways.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "host/ba/bal_problem.hpp"
#include "host/ba/synthetic.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/synthetic_two_view.hpp"
#include "testbench/reliability/cli_run.hpp"

namespace lmhls::test {
namespace {

std::size_t entries(const TempDir& dir) {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) n += e.path().filename().string()[0] != '.';
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    n += e.path().filename().string().find(".tmp.") != std::string::npos;  // a leftover temporary counts too
  return n;
}

// Runs `a` and `b` (lmhls argument strings) at the same time, `rounds` times, and checks the shared
// output after each round.
void race(const TempDir& dir, const std::string& a, const std::string& b, const std::string& out, int rounds) {
  const std::string alone_a = dir / "alone_a", alone_b = dir / "alone_b";
  ASSERT_EQ(run_cli(a + " --out " + alone_a, dir).code, 0);
  ASSERT_EQ(run_cli(b + " --out " + alone_b, dir).code, 0);
  const std::string want_a = read_text(alone_a), want_b = read_text(alone_b);
  ASSERT_NE(want_a, want_b) << "the two runs must give different results for the test to mean anything";
  const std::size_t files = entries(dir);
  int saw_a = 0, saw_b = 0;
  for (int r = 0; r < rounds; ++r) {
    const std::string cmd = "sh -c '" + lmhls_binary() + " " + a + " --out " + out + " >/dev/null 2>&1 & " +
                            lmhls_binary() + " " + b + " --out " + out + " >/dev/null 2>&1 & wait'";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const std::string got = read_text(out);
    ASSERT_TRUE(got == want_a || got == want_b) << "round " << r << ": a mix or a partial file (" << got.size()
                                                << " bytes; results are " << want_a.size() << " and "
                                                << want_b.size() << ")";
    saw_a += got == want_a;
    saw_b += got == want_b;
    EXPECT_EQ(entries(dir), files + 1) << "a temporary file was left behind";
  }
  std::printf("%d rounds: the first command's result won %d times, the second's %d times\n", rounds, saw_a, saw_b);
}

TEST(ConcurrentWriters, RefineOutIsOneWholeResult) {
  TempDir dir("concurrent_refine");
  for (int k = 0; k < 2; ++k) {
    TwoViewSpec s;
    s.matches = 400;
    s.seed = 7 + k;
    std::string text;
    for (const Match& m : make_two_view(s).noisy)
      text += std::to_string(m.x1) + " " + std::to_string(m.y1) + " " + std::to_string(m.x2) + " " +
              std::to_string(m.y2) + "\n";
    write_text(dir / ("m" + std::to_string(k) + ".txt"), text);
  }
  race(dir, "refine --matches " + (dir / "m0.txt"), "refine --matches " + (dir / "m1.txt"), dir / "F.txt", 10);
}

TEST(ConcurrentWriters, BaOutIsOneWholeResult) {
  TempDir dir("concurrent_ba");
  for (int k = 0; k < 2; ++k) {
    ba::SyntheticOptions o;
    o.cameras = 8;
    o.points = 300;
    o.seed = 20 + k;
    ba::write_bal(dir / ("p" + std::to_string(k) + ".bal"), ba::make_synthetic(o).initial);
  }
  race(dir, "ba " + (dir / "p0.bal") + " --quiet --max-iterations 3",
       "ba " + (dir / "p1.bal") + " --quiet --max-iterations 3", dir / "refined.bal", 6);
}

}  // namespace
}  // namespace lmhls::test
