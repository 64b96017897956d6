// `refine --pairs LIST --jobs 2`: the output of a long batch is, line for line, what running each pair
// alone prints, in list order. The list repeats a few rendered pairs (and a missing image and a malformed
// line, which must fail the same way in place) in a shuffled order, so a line printed for the wrong pair
// or out of order shows. Length: LMHLS_BATCH_LINES (default 24; scripts/soak.sh runs 1000).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "host/image/render_scene.hpp"
#include "testbench/common/render_cache.hpp"
#include "testbench/reliability/cli_run.hpp"

namespace lmhls::test {
namespace {

// The fields that depend on the run and not on the pair: timings, and the position in the list.
nlohmann::json comparable(nlohmann::json j) {
  j.erase("timings_ms");
  j.erase("pair");
  j.erase("line");
  return j;
}

TEST(BatchOrder, LongBatchEqualsEachPairAlone) {
  const char* env = std::getenv("LMHLS_BATCH_LINES");
  const int lines = env ? std::atoi(env) : 24;
  TempDir dir("batch_order");
  // Four well-posed pairs of different geometry and texture, small so the batch stays quick.
  std::vector<std::pair<std::string, std::string>> pairs;
  for (int k = 0; k < 4; ++k) {
    image::PairConfig c;
    c.width = 320;
    c.height = 240;
    c.focal_px = 310;
    c.texture_seed = 1 + k;
    c.yaw_deg = -4.0 + 2.5 * k;
    c.baseline_m = 0.4 + 0.1 * k;
    const image::RenderedPair p = cached_render_pair(c);
    const std::string a = dir / ("l" + std::to_string(k) + ".png"), b = dir / ("r" + std::to_string(k) + ".png");
    ASSERT_TRUE(cv::imwrite(a, p.left) && cv::imwrite(b, p.right));
    pairs.emplace_back(a, b);
  }
  pairs.emplace_back(dir / "l0.png", dir / "absent.png");  // fails: missing image (exit 3)

  // Each distinct pair alone: its JSON, or its error.
  std::vector<nlohmann::json> alone;
  for (const auto& [a, b] : pairs) {
    const CliResult r = run_cli("refine " + a + " " + b + " --json", dir);
    if (r.code == 0) {
      alone.push_back(comparable(nlohmann::json::parse(r.out)));
    } else {
      ASSERT_EQ(r.err.rfind("lmhls: ", 0), 0u) << r.err;
      alone.push_back({{"error", r.err.substr(7, r.err.size() - 8)}, {"exit_code", r.code}});
    }
  }
  ASSERT_EQ(alone.back()["exit_code"], 3);

  // The list: shuffled repeats, plus a malformed line every 97 lines from line 11 on.
  std::mt19937 rng(15);
  std::vector<int> which;
  std::ostringstream list;
  for (int i = 0; i < lines; ++i) {
    if (i % 97 == 10) {
      list << "only_one_field.png\n";
      which.push_back(-1);
      continue;
    }
    const int k = int(rng() % pairs.size());
    list << pairs[k].first << " " << pairs[k].second << "\n";
    which.push_back(k);
  }
  const std::string list_path = dir / "pairs.txt";
  write_text(list_path, list.str());
  const CliResult batch = run_cli("refine --pairs " + list_path + " --jobs 2", dir);
  EXPECT_EQ(batch.code, 8) << "some pairs fail, so the batch reports a partial result";

  std::istringstream out(batch.out);
  std::string line;
  int i = 0, mismatches = 0;
  for (; std::getline(out, line); ++i) {
    ASSERT_LT(i, lines) << "more output lines than pairs";
    const nlohmann::json j = nlohmann::json::parse(line);
    EXPECT_EQ(j["pair"], i) << "out of order";
    EXPECT_EQ(j["line"], i + 1);
    if (which[i] < 0) {
      EXPECT_EQ(j["exit_code"], 4) << line;
      EXPECT_NE(j["error"].get<std::string>().find("expected two image paths"), std::string::npos) << line;
      continue;
    }
    nlohmann::json got = comparable(j);
    const nlohmann::json& want = alone[which[i]];
    if (want.contains("error")) {
      got.erase("image1");
      got.erase("image2");
    }
    if (got != want && ++mismatches <= 3)
      ADD_FAILURE() << "line " << i + 1 << " (pair " << which[i] << ") differs from the pair run alone:\n  batch: "
                    << got.dump() << "\n  alone: " << want.dump();
  }
  EXPECT_EQ(i, lines) << "one output line per listed pair";
  EXPECT_EQ(mismatches, 0);
}

}  // namespace
}  // namespace lmhls::test
