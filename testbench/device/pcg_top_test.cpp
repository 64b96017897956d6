// The reduced solve through the shipped PCG tops (host/device/pcg_top.hpp) on C-simulation.
//
// Exactness. The packed solve the tops synthesize does the template's operations in the template's order
// (hls/sba/pcg_solve_packed.hpp), and one call holds the whole system, so on the same tiles the device's
// delta_a and report must equal pcg_solve's on the host to the bit; a wrong packing of a tile, of e or of
// the pair list moves them by far more than rounding.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <utility>
#include <string>
#include <vector>

#include "hls/sba/pcg_solve.hpp"
#include "host/ba/ba_report.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/synthetic.hpp"
#include "host/ba/visibility.hpp"
#include "host/common/errors.hpp"
#include "host/device/pcg_top.hpp"

namespace lmhls::device {
namespace {

// A symmetric positive definite reduced system on the pair pattern of a synthetic problem, shaped as a
// Schur complement is: S = sum over points i of J_i^T J_i, J_i a random 3 x 9 block for each camera that
// sees point i (so tile (j, k) gathers the points both see), plus 1e-3 I. Its conditioning makes CG take
// tens of iterations, past a residual replacement.
template <class T>
struct ReducedSystem {
  ba::Visibility vis;
  std::vector<T> S, e;
};

template <class T>
ReducedSystem<T> reduced_system(int cameras, unsigned seed) {
  ba::SyntheticOptions so;
  so.cameras = cameras;
  so.points = 6 * cameras;
  so.seed = seed;
  ReducedSystem<T> r;
  r.vis = ba::build_visibility(ba::make_synthetic(so).initial);
  const ba::Visibility& v = r.vis;
  std::map<std::pair<int, int>, int> pair_of;
  for (int p = 0; p < v.num_pairs(); ++p) pair_of[{v.pair_cam[2 * p], v.pair_cam[2 * p + 1]}] = p;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> S(81 * static_cast<std::size_t>(v.num_pairs()), 0.0);
  for (int i = 0; i < v.n; ++i) {
    const int b = v.point_ptr[i], n = v.point_ptr[i + 1] - b;
    std::vector<double> J(27 * static_cast<std::size_t>(n));
    for (double& x : J) x = u(rng);
    for (int a = 0; a < n; ++a)
      for (int c = 0; c < n; ++c) {
        const int j = v.point_cam[b + a], k = v.point_cam[b + c];
        if (j > k) continue;
        double* t = S.data() + 81 * static_cast<std::size_t>(pair_of.at({j, k}));
        for (int x = 0; x < 9; ++x)
          for (int y = 0; y < 9; ++y)
            for (int q = 0; q < 3; ++q) t[9 * x + y] += J[27 * a + 9 * q + x] * J[27 * c + 9 * q + y];
      }
  }
  for (int j = 0; j < v.m; ++j)
    for (int x = 0; x < 9; ++x) S[81 * static_cast<std::size_t>(v.diag_pair[j]) + 10 * x] += 1e-3;
  r.S.assign(S.begin(), S.end());
  r.e.resize(9 * static_cast<std::size_t>(v.m));
  for (T& x : r.e) x = T(u(rng));
  return r;
}

template <class T>
void expect_top_equals_template(T tolerance, int max_iterations, T model_tolerance, int more_than) {
  const ReducedSystem<T> r = reduced_system<T>(300, 5);
  const ba::Visibility& v = r.vis;
  constexpr int kCameras = 512, kPairs = 1 << 15, kIt = 2000;
  ASSERT_LE(v.m, kCameras);
  ASSERT_LE(v.num_pairs(), kPairs);
  std::vector<T> want(9 * static_cast<std::size_t>(v.m)), minv(81 * static_cast<std::size_t>(v.m)), work(3 * want.size());
  sba::PcgReport<T> want_rep{};
  const sba::SbaStatus want_st = sba::pcg_solve<T, kCameras, kPairs, kIt>(
      v.m, v.num_pairs(), v.pair_cam.data(), v.diag_pair.data(), r.S.data(), r.e.data(), tolerance, max_iterations,
      want.data(), minv.data(), work.data(), &want_rep, model_tolerance);
  ASSERT_EQ(want_st, sba::SbaStatus::kOk);
  DeviceOptions o;
  o.backend = Backend::kCsim;
  o.part = Part::kU55c;
  PcgDevice<T> dev(o, v.m, v.pair_cam, v.diag_pair);
  std::vector<T> got(want.size(), T(-7));
  sba::PcgReport<T> rep{};
  EXPECT_EQ(dev.run(r.S.data(), r.e.data(), tolerance, max_iterations, model_tolerance, got.data(), &rep), want_st);
  EXPECT_EQ(dev.bytes_moved_last_run(), dev.bytes_per_run()) << "the call moves what the plan predicts";
  EXPECT_EQ(got, want);
  EXPECT_EQ(rep.iterations, want_rep.iterations);
  EXPECT_EQ(rep.relative_residual, want_rep.relative_residual);
  EXPECT_EQ(rep.converged, want_rep.converged);
  EXPECT_GT(want_rep.iterations, more_than);
}

TEST(DevicePcg, TheFloatTopSolvesAsTheTemplateBitForBit) {
  expect_top_equals_template<float>(1e-4f, 2000, 0.0f, 10);   // past a residual replacement
  expect_top_equals_template<float>(1e-30f, 25, 0.0f, 24);    // stopped at the iteration limit
}

TEST(DevicePcg, TheDoubleTopSolvesAsTheTemplateBitForBit) {
  expect_top_equals_template<double>(1e-10, 2000, 0.0, 20);   // past two residual replacements
  expect_top_equals_template<double>(1e-30, 2000, 0.1, 2);    // stopped by the model-decrease test
}

TEST(DevicePcg, OnlyTheU55cHasATopAndAProblemOverItsMaximaIsRefused) {
  EXPECT_EQ(pcg_top_or_null(false, Part::kKc705), nullptr) << "the KC705 has no URAM for the CG vectors";
  EXPECT_EQ(pcg_top_or_null(true, Part::kKc705), nullptr);
  ASSERT_NE(pcg_top_or_null(false, Part::kU55c), nullptr);
  ASSERT_NE(pcg_top_or_null(true, Part::kU55c), nullptr);
  DeviceOptions o;
  o.backend = Backend::kCsim;
  const std::vector<int> one_pair = {0, 0}, one_diag = {0};
  try {
    PcgDevice<double> dev(o, 1, one_pair, one_diag);
    FAIL() << "a PCG top was found for the KC705";
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), ExitCode::kDeviceUnavailable);
  }
  o.part = Part::kU55c;
  const int m = pcg_top_or_null(false, Part::kU55c)->max_cameras + 1;
  std::vector<int> pairs, diag;
  for (int j = 0; j < m; ++j) {
    pairs.push_back(j);
    pairs.push_back(j);
    diag.push_back(j);
  }
  try {
    PcgDevice<double> dev(o, m, pairs, diag);
    FAIL() << "a problem of " << m << " cameras was accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), ExitCode::kDeviceUnavailable);
    EXPECT_NE(std::string(e.what()).find("the problem has " + std::to_string(m) + " cameras"), std::string::npos)
        << e.what();
  }
}

// Bundle adjustment with --solver pcg on the U55C's tops: every step's reduced solve is one call of the
// PCG top, and the run follows the template's (whose S-tile engine runs at TermII 1, other lanes: S differs
// in its last bits). In double the steps are the same: final costs within 1e-9 relative after 4 steps, as in
// DeviceSTile's run. In float a last-bit difference in S changes a CG solve's stopping iteration and so the
// next steps; both runs go on to convergence (the function tolerance, 1e-6 relative change) and their
// costs agree within a few times that, 1e-5. On the KC705, whose design has no PCG top, the solve stays on
// the host.
TEST(DevicePcg, BundleAdjustmentSolvesEveryStepOnTheTop) {
  ba::SyntheticOptions so;
  so.cameras = 200;
  so.points = 2000;
  so.seed = 9;
  const ba::BalProblem p = ba::make_synthetic(so).initial;
  for (const bool single : {false, true}) {
    SCOPED_TRACE(single ? "float" : "double");
    ba::BaOptions t;
    t.use_float = single;
    t.max_iterations = single ? 50 : 4;
    t.solver = ba::SolverKind::kPcg;
    t.device.part = Part::kU55c;
    ba::BaOptions c = t;
    c.device.backend = Backend::kCsim;
    const ba::BaResult a = ba::bundle_adjust(p, t), b = ba::bundle_adjust(p, c);
    EXPECT_EQ(b.pcg_use.top, single ? "sba_pcg_float_c10240" : "sba_pcg_double_c10240");
    EXPECT_EQ(b.pcg_use.calls, 1);
    if (!single) EXPECT_EQ(b.iterations, a.iterations);
    if (single) EXPECT_STREQ(ba::status_name(b.status), "converged_function");
    if (single) EXPECT_STREQ(ba::status_name(a.status), "converged_function");
    EXPECT_LT(b.final_cost, 0.5 * b.initial_cost);
    EXPECT_NEAR(b.final_cost, a.final_cost, (single ? 1e-5 : 1e-9) * a.final_cost);
    const nlohmann::json s = ba::hw_model_json(b)["s_solve_model"];
    EXPECT_EQ(s["device"]["top"], b.pcg_use.top);
    EXPECT_EQ(s["pcg"]["top"], b.pcg_use.top);
    EXPECT_EQ(s["pcg"]["priced_as"], "the shipped top's loops");
    EXPECT_EQ(ba::hw_model_json(b)["fit"]["uram_design"], sba::pcg_top_uram_blocks(10240));
    ba::BaOptions k = c;
    k.device.part = Part::kKc705;
    const ba::BaResult on_kc705 = ba::bundle_adjust(p, k);
    EXPECT_TRUE(on_kc705.pcg_use.top.empty()) << "the KC705's design has no PCG top";
    EXPECT_TRUE(ba::hw_model_json(on_kc705)["s_solve_model"]["device"]["top"].is_null());
    if (!single) EXPECT_EQ(on_kc705.iterations, b.iterations);
  }
}

}  // namespace
}  // namespace lmhls::device
