// BAL reader (`lmhls ba PROBLEM`): parse_bal on arbitrary text.
// Properties: either a problem that is consistent (counts match the arrays, every index in range, every
// camera and point observed, every value finite) and reads back identical after format_bal, or a UserError
// of class 4 whose message is one printable line naming the file. Run with -malloc_limit_mb (scripts/
// fuzz.sh): a lying header that made the reader allocate for it would be reported as a crash.
#include <cmath>
#include <vector>

#include "fuzz/harness/fuzz_common.hpp"
#include "host/ba/bal_problem.hpp"

using namespace lmhls;

namespace {
bool all_finite(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const ba::BalProblem p = ba::parse_bal(text, "fuzz.bal");
    const int m = p.num_cameras, n = p.num_points, k = p.num_observations;
    FUZZ_CHECK(m > 0 && n > 0 && k > 0, "empty problem accepted");
    FUZZ_CHECK(p.obs_camera.size() == std::size_t(k) && p.obs_point.size() == std::size_t(k) &&
                   p.observations.size() == 2 * std::size_t(k) && p.cameras.size() == 9 * std::size_t(m) &&
                   p.points.size() == 3 * std::size_t(n),
               "array sizes disagree with the counts");
    std::vector<char> cam(m, 0), pt(n, 0);
    for (int o = 0; o < k; ++o) {
      FUZZ_CHECK(p.obs_camera[o] >= 0 && p.obs_camera[o] < m && p.obs_point[o] >= 0 && p.obs_point[o] < n,
                 "index out of range accepted");
      cam[p.obs_camera[o]] = pt[p.obs_point[o]] = 1;
    }
    for (char c : cam) FUZZ_CHECK(c, "unobserved camera accepted");
    for (char c : pt) FUZZ_CHECK(c, "unobserved point accepted");
    FUZZ_CHECK(all_finite(p.observations) && all_finite(p.cameras) && all_finite(p.points), "non-finite accepted");
    const ba::BalProblem q = ba::parse_bal(ba::format_bal(p), "roundtrip.bal");
    FUZZ_CHECK(q.obs_camera == p.obs_camera && q.obs_point == p.obs_point && q.observations == p.observations &&
                   q.cameras == p.cameras && q.points == p.points,
               "format_bal does not read back identical");
  } catch (const UserError& e) {
    fuzz::check_message(e, "fuzz.bal", {ExitCode::kInputMalformed});
  }
  return 0;
}
