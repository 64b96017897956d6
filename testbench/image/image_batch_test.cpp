// Batch mode: `lmhls refine --pairs LIST --jobs 2` with one broken pair (a missing image) and one malformed
// line among good pairs: every good pair still gets its result, the broken ones their error, one JSON line
// each in list order on stdout, a progress bar on stderr, and the exit code says that something failed.
#include "host/common/errors.hpp"
#include "image_test_util.hpp"

namespace lmhls::test {
namespace {

std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(ImageBatch, OneBrokenPairDoesNotStopTheOthers) {
  ScratchDir dir("batch");
  image::PairConfig a = small_config(), b = small_config();
  b.baseline_m = 0.3;
  b.yaw_deg = 2;
  write_pair(a, dir / "a1.png", dir / "a2.png");
  write_pair(b, dir / "b1.png", dir / "b2.png");
  // Relative paths are resolved against the list's folder.
  std::ofstream(dir / "list.txt") << "# pairs\n"
                                  << "a1.png a2.png\n"
                                  << "a1.png missing.png\n"
                                  << "\n"
                                  << "only_one_field.png\n"
                                  << (dir / "b1.png") << " " << (dir / "b2.png") << "\n";
  const CliRun run = run_lmhls("refine --pairs " + (dir / "list.txt") + " --jobs 2", dir);
  EXPECT_EQ(run.code, static_cast<int>(ExitCode::kPartialBatch)) << run.err;
  const std::vector<nlohmann::json> lines = json_lines(run.out);
  ASSERT_EQ(lines.size(), 4u) << run.out;
  for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_EQ(lines[i].at("pair").get<std::size_t>(), i);
  for (std::size_t i : {0u, 3u}) {
    EXPECT_FALSE(lines[i].contains("error")) << lines[i].dump();
    EXPECT_EQ(lines[i].at("F").size(), 9u);
    EXPECT_GT(lines[i].at("inliers").get<int>(), 50);
  }
  EXPECT_EQ(lines[1].at("exit_code").get<int>(), static_cast<int>(ExitCode::kInputMissing));
  EXPECT_NE(lines[1].at("error").get<std::string>().find("missing.png"), std::string::npos);
  EXPECT_EQ(lines[2].at("exit_code").get<int>(), static_cast<int>(ExitCode::kInputMalformed));
  EXPECT_EQ(lines[2].at("line").get<int>(), 5);
  // Worker threads do not change results: pair 0 gives bit-identical F when run on its own.
  const CliRun single = run_lmhls("refine " + (dir / "a1.png") + " " + (dir / "a2.png") + " --json", dir);
  ASSERT_EQ(single.code, 0) << single.err;
  EXPECT_EQ(nlohmann::json::parse(single.out).at("F"), lines[0].at("F"));
  // Progress on stderr reached 4/4.
  EXPECT_NE(run.err.find("4/4 pairs, 2 failed"), std::string::npos) << run.err;
}

TEST(ImageBatch, DegeneratePairHasItsResultLineWithExitCodeSix) {
  // A planar pair in a batch: its line is the full result (degenerate, H) plus the exit code a single run
  // gives, and it counts as failed.
  ScratchDir dir("batch_planar");
  image::PairConfig plane = small_config();
  plane.planar_only = true;
  write_pair(small_config(), dir / "a1.png", dir / "a2.png");
  write_pair(plane, dir / "p1.png", dir / "p2.png");
  std::ofstream(dir / "list.txt") << "a1.png a2.png\np1.png p2.png\n";
  const CliRun run = run_lmhls("refine --pairs " + (dir / "list.txt") + " --jobs 1", dir);
  EXPECT_EQ(run.code, static_cast<int>(ExitCode::kPartialBatch)) << run.err;
  const std::vector<nlohmann::json> lines = json_lines(run.out);
  ASSERT_EQ(lines.size(), 2u) << run.out;
  EXPECT_TRUE(lines[0].at("degenerate").is_null());
  EXPECT_FALSE(lines[0].contains("exit_code"));
  EXPECT_EQ(lines[1].at("degenerate").get<std::string>(), "planar");
  EXPECT_EQ(lines[1].at("exit_code").get<int>(), static_cast<int>(ExitCode::kDegenerate));
  EXPECT_EQ(lines[1].at("H").size(), 9u);
}

TEST(ImageBatch, AllGoodPairsExitZeroAndMissingListFails) {
  ScratchDir dir("batch_ok");
  write_pair(small_config(), dir / "a1.png", dir / "a2.png");
  std::ofstream(dir / "list.txt") << "a1.png a2.png\na2.png a1.png\n";
  const CliRun run = run_lmhls("refine --pairs " + (dir / "list.txt"), dir);
  EXPECT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(json_lines(run.out).size(), 2u);
  const CliRun missing = run_lmhls("refine --pairs " + (dir / "nope.txt"), dir);
  EXPECT_EQ(missing.code, static_cast<int>(ExitCode::kInputMissing));
  EXPECT_NE(missing.err.find("nope.txt"), std::string::npos);
}

}  // namespace
}  // namespace lmhls::test
