// The evaluation and linearisation tops (hls/tops/sba_jacobian_*) through the device layer: call after call,
// they write the records the template path forms from projection_error, jacobian and robust_weights, to the
// bit, and the cost the template's evaluation gives (to the bit in one call, within a sum's rounding over
// several).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "hls/common/robust_loss.hpp"
#include "hls/sba/camera_blocks.hpp"
#include "hls/sba/jacobian.hpp"
#include "hls/sba/projection_error.hpp"
#include "hls/sba/robust_loss.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/synthetic.hpp"
#include "host/ba/visibility.hpp"
#include "host/common/errors.hpp"
#include "host/device/camera_blocks_top.hpp"
#include "host/device/design_memory.hpp"
#include "host/device/jacobian_top.hpp"
#include "host/device/resident_buffer.hpp"
#include "host/device/top_call.hpp"
#include "testbench/device/camera_runs_scene.hpp"

namespace lmhls::device {
namespace {

// The template path's records (what the adjuster's linearize hands the camera blocks) and cost, and the
// top's, for each loss, on a problem of `cameras` cameras (4500: two calls).
template <class T>
void expect_records_equal_template_path(int cameras, int calls, Part part = Part::kKc705) {
  ba::SyntheticOptions so;
  so.cameras = cameras;
  so.points = 2 * cameras;
  so.seed = 8;
  so.min_views = 2;
  so.max_views = 3;
  const ba::BalProblem p = ba::make_synthetic(so).initial;
  const ba::Visibility v = ba::build_visibility(p, ba::TermLists::kCountOnly, ba::PointOrder::kByFirstCamera);
  const std::size_t nnz = static_cast<std::size_t>(v.nnz);
  std::vector<T> cams(p.cameras.begin(), p.cameras.end()), pts(3 * static_cast<std::size_t>(v.n)), meas(2 * nnz);
  for (int i = 0; i < v.n; ++i)
    for (int c = 0; c < 3; ++c) pts[3 * i + c] = T(p.points[3 * static_cast<std::size_t>(v.point_file[i]) + c]);
  for (std::size_t o = 0; o < nnz; ++o)
    for (int c = 0; c < 2; ++c) meas[2 * o + c] = T(p.observations[2 * static_cast<std::size_t>(v.file_obs[o]) + c]);
  constexpr int kCams = 1 << 13, kPoints = 1 << 14, kObs = 1 << 16;
  ASSERT_LE(v.m, kCams);
  ASSERT_LE(v.n, kPoints);
  ASSERT_LE(v.nnz, kObs);
  DeviceOptions o;
  o.backend = Backend::kCsim;
  o.part = part;
  JacobianDevice<T> dev(o, CameraRunLayout{v.m, v.cam_ptr, v.obs_point}, meas.data());
  EXPECT_EQ(dev.calls(), calls);
  // Its host buffers at most the whole problem's (the largest call is at most the problem), far below the
  // ports' depths (262144 points of 64 bytes alone: 16 MiB): cameras and points packed, measurements twice
  // (every observation's, and one call's), the counts and indices.
  EXPECT_LE(dev.host_buffer_bytes(), 64 * (sba::JacobianWords<T>::kCamera * std::size_t(v.m) + v.n) +
                                         2 * sizeof(sba::ObservedPoint<T>) * nnz + sizeof(int) * (std::size_t(v.m) + nnz));
  ResidentArray<AxiWord512<T>> records = dev.new_records();
  ASSERT_EQ(records.size(), dev.record_words());
  ASSERT_NE(records.host(), nullptr) << "C-simulation addresses the records on the host";
  for (const RobustLoss loss : {RobustLoss::kNone, RobustLoss::kHuber, RobustLoss::kCauchy}) {
    SCOPED_TRACE(static_cast<int>(loss));
    const T scale = T(0.5);  // px: the synthetic residuals lie on both sides of it
    std::vector<T> pred(2 * nnz), err(2 * nnz), A(18 * nnz), B(6 * nnz);
    sba::CostSum cost = 0;
    ASSERT_EQ((sba::projection_error<T, kCams, kPoints, kObs>(v.m, v.n, v.cam_ptr.data(), v.obs_point.data(),
                                                               cams.data(), pts.data(), meas.data(), pred.data(),
                                                               err.data(), &cost)),
              sba::SbaStatus::kOk);
    if (loss != RobustLoss::kNone)
      ASSERT_EQ((sba::robust_cost<T, kObs>(v.nnz, err.data(), loss, scale, &cost)), sba::SbaStatus::kOk);
    ASSERT_EQ((sba::jacobian<T, kCams, kPoints, kObs>(v.m, v.n, v.cam_ptr.data(), v.obs_point.data(), cams.data(),
                                                       pts.data(), sba::JacobianMode::kAnalytic, A.data(), B.data())),
              sba::SbaStatus::kOk);
    const std::vector<T> B_plain = B;
    if (loss != RobustLoss::kNone)
      sba::robust_weights<T, kObs>(v.nnz, loss, scale, err.data(), A.data(), B.data());
    std::vector<AxiWord512<T>> flat(nnz * sba::CameraBlocksWords<T>::kRecord);
    sba::pack_jacobian_records<T>(0, v.nnz, A.data(), B.data(), err.data(), flat.data());
    sba::CostSum on_top = -1;
    ASSERT_EQ(dev.run(cams.data(), pts.data(), loss, scale, records, &on_top), sba::SbaStatus::kOk);
    EXPECT_EQ(dev.bytes_moved_last_run(), dev.bytes_per_run()) << "the calls move what the plan predicts";
    long weighted = 0;
    for (std::size_t w = 0; w < flat.size(); ++w)
      for (int l = 0; l < AxiWord512<T>::kLanes; ++l) {
        ASSERT_EQ(flat[w].v[l], records.host()[w].v[l]) << "observation " << w / sba::CameraBlocksWords<T>::kRecord;
        weighted += loss != RobustLoss::kNone && l == 0 && w % sba::CameraBlocksWords<T>::kRecord == 0 &&
                    flat[w].v[0] != B_plain[6 * (w / sba::CameraBlocksWords<T>::kRecord)];
      }
    if (loss == RobustLoss::kCauchy) EXPECT_GT(weighted, 0) << "the loss weighs some records";
    // One call sums as the template does, on the same lanes; several add their sums: a sum of nnz positive
    // terms in double, in another order, within nnz units of its last place.
    if (calls == 1)
      EXPECT_EQ(on_top, cost);
    else
      EXPECT_NEAR(on_top, cost, static_cast<double>(v.nnz) * std::ldexp(cost, -52));
  }
  // Only the calls' costs cross the link; the records stay on the board for the camera-blocks top, which
  // then receives only its cameras' observation counts.
  EXPECT_EQ(dev.bytes_per_run().from_device, 8L * calls);
  CameraBlocksDevice<T> blocks(o, CameraRunLayout{v.m, v.cam_ptr, v.obs_point});
  const long rec = 64L * sba::CameraBlocksWords<T>::kRecord;
  EXPECT_EQ(blocks.bytes_per_run_from_records().to_device, 4L * v.m);
  EXPECT_EQ(blocks.bytes_per_run().to_device, 4L * v.m + rec * v.nnz);
  EXPECT_EQ(blocks.bytes_per_run_from_records().from_device, blocks.bytes_per_run().from_device);
  std::vector<T> U(81 * static_cast<std::size_t>(v.m)), W(27 * nnz), eps_a(9 * static_cast<std::size_t>(v.m));
  blocks.run_records(records, U.data(), W.data(), eps_a.data());
  EXPECT_EQ(blocks.bytes_moved_last_run(), blocks.bytes_per_run_from_records()) << "the calls move what the plan predicts";
}

// A resident range is an argument of the call (its bytes, where it starts in the buffer) that moves nothing
// but, for a buffer with a host copy, the writer's range coming back; through XRT a buffer without one has
// no host words. Placed on the host (the board's memory cannot hold it), the same ranges are plain inputs
// and outputs.
TEST(DeviceResident, ARangeOnTheBoardMovesNothingButTheCopyBackAndOnTheHostMovesAsAnArgument) {
  DeviceOptions csim;
  csim.backend = Backend::kCsim;
  using Word = AxiWord512<double>;
  ResidentArray<Word> a(csim, 10, HostCopy::kNone, Placement::kBoard), b(csim, 10, HostCopy::kNone, Placement::kBoard);
  EXPECT_NE(a.read("x", 0, 1).resident, b.read("x", 0, 1).resident) << "each buffer has its own name";
  const TopArg r = a.read("jac", 4, 3);
  EXPECT_EQ(r.kind, TopArg::Kind::kResident);
  EXPECT_EQ(r.bytes, 3 * sizeof(Word));
  EXPECT_EQ(r.offset, 4 * sizeof(Word));
  EXPECT_EQ(r.resident_bytes, 10 * sizeof(Word));
  EXPECT_EQ(r.data, a.host() + 4);
  EXPECT_FALSE(a.written("jac", 4, 3).read_back) << "no host copy: nothing comes back";
  ResidentArray<Word> kept(csim, 10, HostCopy::kKept, Placement::kBoard), via_host(csim, 10, HostCopy::kKept, Placement::kHost);
  int n = 3;
  std::vector<double> in(5), out(2);
  auto moved = [&](const TopArg& x) {
    return transfer_bytes(TopCall{"t",
                                  {{TopArg::Kind::kScalar, "n", &n, sizeof n},
                                   {TopArg::Kind::kIn, "in", in.data(), sizeof(double) * in.size()},
                                   x,
                                   {TopArg::Kind::kOut, "out", out.data(), sizeof(double) * out.size()}},
                                  0});
  };
  const long w = sizeof(Word);
  EXPECT_EQ(moved(r).to_device, 40);
  EXPECT_EQ(moved(r).from_device, 16);
  EXPECT_EQ(moved(kept.read("w", 2, 3)).from_device, 16) << "a reader of a kept buffer moves nothing either";
  EXPECT_EQ(moved(kept.written("w", 2, 3)).from_device, 16 + 3 * w) << "the writer's range comes back";
  EXPECT_EQ(moved(kept.written("w", 2, 3)).to_device, 40);
  EXPECT_EQ(moved(via_host.read("w", 2, 3)).to_device, 40 + 3 * w) << "on the host, a read range is sent";
  EXPECT_EQ(moved(via_host.written("w", 2, 3)).from_device, 16 + 3 * w) << "and a written one received";
  EXPECT_EQ(via_host.read("w", 2, 3).kind, TopArg::Kind::kIn);
  EXPECT_EQ(via_host.written("w", 2, 3).data, via_host.host() + 2);
  // Swapping two buffers (the adjuster's accepted candidate) swaps their names with their words.
  const std::uint64_t name_a = a.read("x", 0, 1).resident, name_b = b.read("x", 0, 1).resident;
  a.swap(b);
  EXPECT_EQ(a.read("x", 0, 1).resident, name_b);
  EXPECT_EQ(b.read("x", 0, 1).resident, name_a);
  DeviceOptions xrt;
  xrt.backend = Backend::kXrt;
  const ResidentArray<AxiWord512<float>> on_board(xrt, 1 << 20, HostCopy::kNone, Placement::kBoard);
  EXPECT_EQ(on_board.host(), nullptr);
  EXPECT_EQ(on_board.read("jac", 8, 8).data, nullptr);
  EXPECT_EQ(on_board.bytes(), (std::size_t{1} << 20) * 64);
  EXPECT_NE(ResidentArray<Word>(xrt, 4, HostCopy::kKept, Placement::kBoard).host(), nullptr);
  EXPECT_NE(ResidentArray<Word>(xrt, 4, HostCopy::kNone, Placement::kHost).host(), nullptr);
}

// The design's memory: problem-sized resident buffers in place of the six ports' arrays when the whole
// fits the part, else every port at its depth (the fixed size of before); the placement flips where the
// total would pass the budget.
TEST(DeviceResident, TheBuffersStayOnTheBoardOnlyWhereThePartHoldsThem) {
  for (const bool single : {true, false}) {
    SCOPED_TRACE(single);
    const long budget = Kc705Memory::kExternalMemoryBytes;
    const SbaDesignMemory small = sba_design_memory(single, Part::kKc705, 200000, budget), big = sba_design_memory(single, Part::kKc705, 5000000, budget);
    ASSERT_TRUE(small.resident);
    ASSERT_FALSE(big.resident);
    EXPECT_EQ(big.resident_bytes, 0);
    EXPECT_LE(small.total(), budget);
    const long word = 64, per_obs = word * (single ? (2 * 2 + 2 + 2) : (2 * 4 + 4 + 4));  // 2 records, W, Y
    EXPECT_EQ(small.resident_bytes, 200000 * per_obs);
    EXPECT_LT(small.tops_bytes, big.tops_bytes) << "the resident ports need no arrays of their own";
    const long most = (budget - small.tops_bytes) / per_obs;  // the largest problem kept on the board
    EXPECT_TRUE(sba_design_memory(single, Part::kKc705, most, budget).resident);
    EXPECT_FALSE(sba_design_memory(single, Part::kKc705, most + 1, budget).resident);
  }
}

TEST(DeviceJacobian, CallsOfTheFloatTopEqualTheTemplatePathBitForBit) {
  expect_records_equal_template_path<float>(4500, 2);
}
// The U55C's own double linearisation top (II 8) likewise.
TEST(DeviceJacobian, CallsOfTheU55cDoubleTopEqualTheTemplatePathBitForBit) {
  expect_records_equal_template_path<double>(4500, 2, Part::kU55c);
}
TEST(DeviceJacobian, CallsOfTheDoubleTopEqualTheTemplatePathBitForBit) {
  expect_records_equal_template_path<double>(4500, 2);
}
TEST(DeviceJacobian, OneCallOfEachTopSumsTheCostAsTheTemplate) {
  expect_records_equal_template_path<float>(300, 1);
  expect_records_equal_template_path<double>(300, 1);
}

// A point index outside the call is the top's kBadLayout, never a read outside its arrays.
TEST(DeviceJacobian, AnObservationOfAPointOutsideTheCallIsReported) {
  constexpr int kCams = 4, kObs = 8, kPoints = 4;
  const int counts[kCams] = {2, 0, 0, 0}, obs_point[kObs] = {0, 5, 0, 0, 0, 0, 0, 0};
  AxiWord512<double> cameras[kCams * 2] = {}, points[kPoints] = {}, jac[kObs * 4] = {};
  sba::ObservedPoint<double> measured[kObs] = {};
  double cost[1] = {0};
  cameras[0].v[5] = -5;
  cameras[0].v[6] = 1;
  points[0].v[0] = 0.25;
  EXPECT_EQ((sba::jacobian_records_packed<double, kCams, kObs, kPoints>(1, 1, counts, obs_point, cameras, points,
                                                                       measured, 0, 1.0, jac, cost)),
            sba::SbaStatus::kBadLayout);
  EXPECT_EQ((sba::jacobian_records_packed<double, kCams, kObs, kPoints>(1, 1, counts, obs_point, cameras, points,
                                                                       measured, 3, 1.0, jac, cost)),
            sba::SbaStatus::kTooLarge)
      << "loss 3 is no RobustLoss";
}

// The tops compute the analytic Jacobian only: asking for central differences on a device backend is
// refused in one line, before any work.
TEST(DeviceJacobian, FiniteDifferencesOnTheTopsAreRefusedInOneLine) {
  ba::BaOptions c;
  c.device.backend = Backend::kCsim;
  c.jacobian = sba::JacobianMode::kCentralDifference;
  c.max_iterations = 1;
  try {
    ba::bundle_adjust(camera_runs_scene(), c);
    FAIL() << "--jacobian fd ran on the tops";
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), ExitCode::kUsage);
    EXPECT_NE(std::string(e.what()).find("--jacobian fd has no shipped top"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lmhls::device
