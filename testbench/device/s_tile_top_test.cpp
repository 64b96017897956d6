// The S-tile engine through the device layer: a problem of more cameras than a shipped top holds, cut into
// calls, renumbered into the top's index space and reassembled.
//
// Exactness. The packed engine the tops synthesize and the flat engine do the same operations in the same
// order for the same FPU table, fold width and TermII (hls/sba/s_tile_engine.hpp), and a call's tile
// depends only on its own pair's terms; so the tiles of a plan of calls must equal, bit for bit, those of
// the flat engine run with the top's parameters on the whole problem. Any renumbering error (a wrong row,
// Y block or W block) changes a tile by far more than rounding.
//
// Bundle adjustment on csim against the template: the template's engine runs at TermII 1 (other lanes,
// so other roundings of the same sums). In double, S then differs in its last bits and the LM takes the
// same steps: final costs within 1e-9 relative (u = 1.1e-16 amplified by the reduced system's condition,
// below 1e7 here). In float, a rounding can move one step's acceptance or the stop test (function
// tolerance 1e-6 relative change), so the costs agree to within a few times that: 1e-5 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hls/fpu/fpu_traits.hpp"
#include "hls/sba/augment.hpp"
#include "hls/sba/back_substitution.hpp"
#include "hls/sba/gradients.hpp"
#include "hls/sba/normal_blocks.hpp"
#include "hls/sba/reduced_rhs.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "hls/sba/v_inverse.hpp"
#include "hls/sba/y_blocks.hpp"
#include "host/ba/ba_report.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/synthetic.hpp"
#include "host/ba/visibility.hpp"
#include "host/common/errors.hpp"
#include "host/device/back_sub_top.hpp"
#include "host/device/camera_blocks_top.hpp"
#include "host/device/point_blocks_top.hpp"
#include "host/device/e_rhs_top.hpp"
#include "host/device/s_tile_top.hpp"
#include "host/device/v_inverse_top.hpp"
#include "host/device/resident_buffer.hpp"
#include "host/device/y_blocks_top.hpp"
#include "testbench/device/camera_runs_scene.hpp"

namespace lmhls::device {
namespace {

ba::BalProblem banded(int cameras, int points, std::uint64_t seed) {
  ba::SyntheticOptions o;
  o.cameras = cameras;
  o.points = points;
  o.seed = seed;
  o.min_views = 2;
  o.max_views = 8;
  return ba::make_synthetic(o).initial;
}

STileLayout layout_of(const ba::Visibility& v) {
  return STileLayout{v.m, v.cam_ptr, v.pair_cam, v.pair_ptr, v.term_y, v.term_w};
}

// Deterministic blocks in [-1, 1): the engine's arithmetic does not care what U*, Y and W hold.
template <class T>
std::vector<T> blocks(std::size_t count, unsigned seed) {
  std::vector<T> out(count);
  unsigned x = seed * 2654435761u + 1;
  for (T& v : out) {
    x = x * 1664525u + 1013904223u;
    v = T(double(x >> 8) / double(1u << 24) * 2 - 1);
  }
  return out;
}

// A device's host buffers are at most the words of the whole problem's data through its ports (its largest
// call is at most the problem), far below the ports' depths on these problems (262144 observations of 4
// words of 64 bytes: 64 MiB for one buffer): `words` are the packed words the problem needs, `bytes` its
// plain arrays (counts, indices, records).
template <class Device>
void expect_problem_sized(const Device& dev, std::size_t words, std::size_t bytes) {
  EXPECT_LE(dev.host_buffer_bytes(), words * 64 + bytes) << "host buffers sized past the problem (the ports' depths?)";
  EXPECT_GT(dev.host_buffer_bytes(), 0u);
}

// The damping the tops apply (line 6) as the host's augment_blocks applies it, in both modes: the clamp
// [0.25, 0.75] inside the blocks' [-1, 1) diagonals, so entries are raised, kept and lowered.
template <class T>
sba::Damping<T> test_damping(sba::DampingMode mode) {
  return sba::Damping<T>{T(0.375), mode, T(0.25), T(0.75)};
}
template <class T, int N>
std::vector<T> damped(const std::vector<T>& blocks_in, const sba::Damping<T>& d) {
  std::vector<T> out(blocks_in.size());
  constexpr int kMax = 1 << 20;
  EXPECT_EQ((sba::augment_blocks<T, kMax, N>(static_cast<int>(blocks_in.size() / (N * N)), blocks_in.data(), d.mu, d.mode,
                                              d.lo, d.hi, out.data())),
            sba::SbaStatus::kOk);
  return out;
}

template <class T, int TermII>
void expect_tiles_equal_flat_engine(sba::DampingMode mode, Part part = Part::kKc705) {
  const ba::BalProblem p = banded(150, 3000, 4);
  const ba::Visibility v = ba::build_visibility(p);
  const std::vector<T> u = blocks<T>(81 * static_cast<std::size_t>(v.m), 1);
  const sba::Damping<T> damping = test_damping<T>(mode);
  const std::vector<T> ustar = damped<T, 9>(u, damping);
  const std::vector<T> y = blocks<T>(27 * static_cast<std::size_t>(v.nnz), 2), w = blocks<T>(27 * static_cast<std::size_t>(v.nnz), 3);
  std::vector<T> flat(81 * static_cast<std::size_t>(v.num_pairs())), on_top(flat.size(), T(-7));
  constexpr int kCams = 256, kObs = 1 << 16, kPairs = 1 << 14, kTerms = 1 << 18;
  ASSERT_LE(v.m, kCams);
  ASSERT_LE(v.nnz, kObs);
  ASSERT_LE(v.num_pairs(), kPairs);
  ASSERT_LE(v.num_terms(), kTerms);
  ASSERT_EQ((sba::s_tile_engine<T, kCams, kObs, kPairs, kTerms, sba::kCnp, Kintex7Fpu200<T>, sba::kSTileFoldWidth, TermII>(
                v.m, v.num_pairs(), v.pair_cam.data(), v.pair_ptr.data(), v.term_y.data(), v.term_w.data(),
                ustar.data(), y.data(), w.data(), flat.data())),
            sba::SbaStatus::kOk);
  DeviceOptions o;
  o.backend = Backend::kCsim;
  o.part = part;
  STileDevice<T> dev(o, layout_of(v));
  ASSERT_EQ(dev.top().term_ii, TermII);
  typedef sba::STileWords<T> Wd;
  expect_problem_sized(dev, Wd::kTile * (std::size_t(v.m) + v.num_pairs()) + 2 * Wd::kBlock * std::size_t(v.nnz),
                       v.num_pairs() * sizeof(sba::STilePair) + v.num_terms() * sizeof(sba::STileTerm));
  EXPECT_GE(dev.calls(), 3) << "150 cameras need several calls of a 64-camera top";
  dev.run(u.data(), damping, y.data(), w.data(), on_top.data());
  EXPECT_EQ(dev.bytes_moved_last_run(), dev.bytes_per_run()) << "the calls move what the plan predicts";
  for (std::size_t e = 0; e < flat.size(); ++e) ASSERT_EQ(flat[e], on_top[e]) << "tile " << e / 81 << " cell " << e % 81;
}

// The top damps U as it loads each row: its tiles equal the flat engine's on the host-damped U*, to the bit.
TEST(DeviceSTile, CallsOfTheFloatTopEqualTheFlatEngineBitForBit) {
  for (const sba::DampingMode mode : {sba::DampingMode::kDiagonal, sba::DampingMode::kAdditive})
    expect_tiles_equal_flat_engine<float, 4>(mode);
}
TEST(DeviceSTile, CallsOfTheDoubleTopEqualTheFlatEngineBitForBit) {
  for (const sba::DampingMode mode : {sba::DampingMode::kDiagonal, sba::DampingMode::kAdditive})
    expect_tiles_equal_flat_engine<double, 13>(mode);
}
// The U55C's own S-tile tops (TermII 2 in float, 4 in double) likewise.
TEST(DeviceSTile, CallsOfTheU55cTopsEqualTheFlatEngineBitForBit) {
  expect_tiles_equal_flat_engine<float, 2>(sba::DampingMode::kDiagonal, Part::kU55c);
  expect_tiles_equal_flat_engine<double, 4>(sba::DampingMode::kDiagonal, Part::kU55c);
}

// The plan against small maxima, so that every limit cuts (and "chunks" a row buffer smaller than some
// cameras' observations): every term of every pair in exactly one record of that pair, in a chunk of its
// row, and every call within the top's maxima with valid local indices.
TEST(DeviceSTile, PlanKeepsEveryCallWithinTheMaxima) {
  const ba::BalProblem p = banded(40, 600, 9);
  const ba::Visibility v = ba::build_visibility(p);
  for (const STileTop top : {STileTop{"small", true, 4, 400, 7, 300, 200, 2}, STileTop{"rows", true, 2, 4000, 100, 3000, 400, 2},
                             STileTop{"terms", true, 64, 4000, 1000, 150, 150, 2},
                             STileTop{"chunks", true, 64, 4000, 1000, 3000, 40, 2}}) {
    SCOPED_TRACE(top.name);
    const std::vector<STileCallPlan> plan = plan_s_tile_calls(top, layout_of(v));
    std::vector<int> covered(static_cast<std::size_t>(v.num_terms()), 0);
    int records = 0;
    for (const STileCallPlan& c : plan) {
      EXPECT_LE(c.local_cameras, top.max_cameras);
      EXPECT_LE(static_cast<int>(c.pairs.size()), top.max_pairs);
      EXPECT_LE(static_cast<int>(c.terms.size()), top.max_terms);
      EXPECT_LE(static_cast<int>(c.y_obs.size()), top.max_obs);
      EXPECT_LE(static_cast<int>(c.w_obs.size()), top.max_obs);
      ASSERT_EQ(c.pair_of.size(), c.pairs.size());
      for (std::size_t q = 0; q < c.pairs.size(); ++q, ++records) {
        const sba::STilePair& r = c.pairs[q];
        const int g = c.pair_of[q];
        const int j = v.pair_cam[2 * static_cast<std::size_t>(g)], k = v.pair_cam[2 * static_cast<std::size_t>(g) + 1];
        ASSERT_GE(r.j, 0);
        ASSERT_LT(r.j, c.local_cameras - 1);
        EXPECT_LE(r.y_count, top.max_row_obs);
        const int carried = c.row_u[static_cast<std::size_t>(r.j)];
        EXPECT_TRUE(carried == j || carried == -1) << "a row carries its camera's U or, past chunk 0, none";
        EXPECT_EQ(r.damp_u, carried == j ? 1 : 0) << "only a row that carries U damps it";
        EXPECT_EQ(r.j == r.k, j == k);
        EXPECT_LT(r.k, c.local_cameras);
        for (int t = r.term_begin; t < r.term_end; ++t) {
          const int y = c.y_obs[static_cast<std::size_t>(r.y_begin + c.terms[t].y)];
          EXPECT_GE(c.terms[t].y, 0);
          EXPECT_LT(c.terms[t].y, r.y_count);
          bool found = false;  // the pair's term naming this Y and W block
          for (int gt = v.pair_ptr[g]; gt < v.pair_ptr[g + 1]; ++gt)
            if (v.term_y[gt] == y && v.term_w[gt] == c.w_obs[static_cast<std::size_t>(c.terms[t].w)]) {
              ++covered[static_cast<std::size_t>(gt)];
              found = true;
            }
          EXPECT_TRUE(found);
        }
      }
    }
    for (int t = 0; t < v.num_terms(); ++t) ASSERT_EQ(covered[static_cast<std::size_t>(t)], 1) << "term " << t;
    EXPECT_GT(plan.size(), 1u);
    if (std::string(top.name) == "chunks") EXPECT_GT(records, v.num_pairs()) << "rows over 40 observations split";
    else EXPECT_EQ(records, v.num_pairs());
  }
}

// A camera of more observations than the row buffer (2100 > 2048 in float, 1024 in double: cameras 0 and 1
// both see all 2100 points): its pairs are cut into a record per chunk of its observations, the host adds their tiles, and
// the S tiles equal the flat engine's up to the reordered sums. Tolerance: an entry sums n terms of 3
// products each; split into chunks, the sum's order changes, so the two differ by at most
// 2 gamma_(n + 16) (the lane folds add 4 levels at most) times the sum of the products' magnitudes, which
// the check takes as 2 (n + 16) u x that sum.
template <class T>
void expect_chunked_rows_equal_flat_engine() {
  const int n = 2100;
  std::vector<int> cam_ptr = {0, n, 2 * n}, pair_cam = {0, 0, 0, 1, 1, 1}, pair_ptr = {0, n, 2 * n, 3 * n};
  std::vector<int> term_y, term_w;
  for (int i = 0; i < n; ++i) term_y.push_back(i), term_w.push_back(i);
  for (int i = 0; i < n; ++i) term_y.push_back(i), term_w.push_back(n + i);
  for (int i = 0; i < n; ++i) term_y.push_back(n + i), term_w.push_back(n + i);
  const STileLayout layout{2, cam_ptr, pair_cam, pair_ptr, term_y, term_w};
  const std::vector<STileCallPlan> plan = plan_s_tile_calls(s_tile_top_for(sizeof(T) == 4, Part::kKc705), layout);
  std::size_t records = 0;
  for (const STileCallPlan& c : plan) records += c.pairs.size();
  const int chunks = (n + s_tile_top_for(sizeof(T) == 4, Part::kKc705).max_row_obs - 1) / s_tile_top_for(sizeof(T) == 4, Part::kKc705).max_row_obs;
  EXPECT_GT(chunks, 1);
  EXPECT_EQ(records, 3u * chunks) << "three pairs, each in every chunk of its row";
  const std::vector<T> u = blocks<T>(81 * 2, 41), y = blocks<T>(27 * 2 * n, 42), w = blocks<T>(27 * 2 * n, 43);
  // Damped as the top damps (a later chunk's zero tile must stay zero: damped, its diagonal would gain mu lo).
  const sba::Damping<T> damping = test_damping<T>(sba::DampingMode::kDiagonal);
  const std::vector<T> ustar = damped<T, 9>(u, damping);
  std::vector<T> flat(81 * 3), on_top(81 * 3, T(-7));
  ASSERT_EQ((sba::s_tile_engine<T, 4, 1 << 13, 8, 1 << 14>(2, 3, pair_cam.data(), pair_ptr.data(), term_y.data(),
                                                            term_w.data(), ustar.data(), y.data(), w.data(), flat.data())),
            sba::SbaStatus::kOk);
  DeviceOptions o;
  o.backend = Backend::kCsim;
  STileDevice<T> dev(o, layout);
  dev.run(u.data(), damping, y.data(), w.data(), on_top.data());
  EXPECT_EQ(dev.bytes_moved_last_run(), dev.bytes_per_run()) << "the calls move what the plan predicts";
  const double unit = std::ldexp(1.0, -std::numeric_limits<T>::digits);
  for (int p = 0; p < 3; ++p)
    for (int r = 0; r < 9; ++r)
      for (int cc = 0; cc < 9; ++cc) {
        double mag = 0;
        for (int t = pair_ptr[p]; t < pair_ptr[p + 1]; ++t)
          for (int q = 0; q < 3; ++q)
            mag += std::fabs(static_cast<double>(y[27 * static_cast<std::size_t>(term_y[t]) + 3 * r + q]) *
                             static_cast<double>(w[27 * static_cast<std::size_t>(term_w[t]) + 3 * cc + q]));
        const std::size_t e = 81 * static_cast<std::size_t>(p) + 9 * r + cc;
        ASSERT_LE(std::fabs(static_cast<double>(on_top[e]) - static_cast<double>(flat[e])), 2 * (n + 16) * unit * mag)
            << "pair " << p << " entry " << r << "," << cc;
      }
}

TEST(DeviceSTile, ACameraOverTheRowBufferIsCutIntoChunksFloat) { expect_chunked_rows_equal_flat_engine<float>(); }
TEST(DeviceSTile, ACameraOverTheRowBufferIsCutIntoChunksDouble) { expect_chunked_rows_equal_flat_engine<double>(); }

ba::Visibility camera_runs_problem() { return ba::build_visibility(camera_runs_scene()); }

// The right-hand side of a problem of more cameras than one call holds (4500 > 4096), call after call of
// the shipped top with the points renumbered per call, equals the flat kernel's to the bit: the same lanes
// and fold per camera.
template <class T>
void expect_e_rhs_equal_flat_kernel() {
  const ba::Visibility v = camera_runs_problem();
  const std::vector<T> ea = blocks<T>(9 * static_cast<std::size_t>(v.m), 8), y = blocks<T>(27 * static_cast<std::size_t>(v.nnz), 9);
  const std::vector<T> eb = blocks<T>(3 * static_cast<std::size_t>(v.n), 10);
  std::vector<T> flat(9 * static_cast<std::size_t>(v.m)), on_top(flat.size(), T(-7));
  constexpr int kCams = 1 << 13, kPoints = 1 << 14, kObs = 1 << 16;
  ASSERT_LE(v.m, kCams);
  ASSERT_LE(v.n, kPoints);
  ASSERT_LE(v.nnz, kObs);
  ASSERT_EQ((sba::reduced_rhs<T, kCams, kPoints, kObs>(v.m, v.cam_ptr.data(), v.obs_point.data(), ea.data(), y.data(),
                                                        eb.data(), flat.data())),
            sba::SbaStatus::kOk);
  DeviceOptions o;
  o.backend = Backend::kCsim;
  ERhsDevice<T> dev(o, CameraRunLayout{v.m, v.cam_ptr, v.obs_point});
  EXPECT_EQ(dev.calls(), 2) << "4500 cameras in calls of at most 4096";
  expect_problem_sized(dev, sba::ERhsWords<T>::kBlock * std::size_t(v.nnz) + v.n + 2 * sba::ERhsWords<T>::kCamera * std::size_t(v.m),
                       sizeof(int) * (std::size_t(v.m) + v.nnz));
  dev.run(ea.data(), y.data(), eb.data(), on_top.data());
  EXPECT_EQ(dev.bytes_moved_last_run(), dev.bytes_per_run()) << "the calls move what the plan predicts";
  for (std::size_t e = 0; e < flat.size(); ++e) ASSERT_EQ(flat[e], on_top[e]) << "camera " << e / 9;
  // Y read where the Y-block top left it, on the board (the same e, Y's words no longer sent) or, when the
  // board cannot hold it, on the host (sent as before).
  for (const Placement placement : {Placement::kBoard, Placement::kHost}) {
    ERhsDevice<T> placed(o, CameraRunLayout{v.m, v.cam_ptr, v.obs_point});
    ResidentArray<AxiWord512<T>> y_words(o, sba::ERhsWords<T>::kBlock * std::size_t(v.nnz), HostCopy::kKept, placement);
    sba::pack_blocks<T, sba::kWBlock, 1>(v.nnz, y.data(), y_words.host());
    std::fill(on_top.begin(), on_top.end(), T(-7));
    placed.run_resident(ea.data(), y_words, eb.data(), on_top.data());
    EXPECT_EQ(placed.bytes_moved_last_run(), placed.bytes_per_run_resident(y_words)) << "the calls move what the plan predicts";
    for (std::size_t e = 0; e < flat.size(); ++e) ASSERT_EQ(flat[e], on_top[e]) << "camera " << e / 9 << ", Y placed";
    EXPECT_EQ(placed.bytes_per_run().to_device - placed.bytes_per_run_resident(y_words).to_device,
              placement == Placement::kBoard ? static_cast<long>(y_words.bytes()) : 0L);
    EXPECT_EQ(placed.bytes_per_run().from_device, placed.bytes_per_run_resident(y_words).from_device);
  }
}

// The camera blocks of more cameras than one call holds (4500 > 4096: 2 calls) equal the flat kernels' to
// the bit: U and eps_a per camera, W per observation.
template <class T>
void expect_camera_blocks_equal_flat_kernels() {
  const ba::Visibility v = camera_runs_problem();
  const std::size_t nnz = static_cast<std::size_t>(v.nnz), m = static_cast<std::size_t>(v.m);
  const std::vector<T> A = blocks<T>(18 * nnz, 21), B = blocks<T>(6 * nnz, 22), err = blocks<T>(2 * nnz, 23);
  std::vector<T> U(81 * m), W(27 * nnz), ea(9 * m);
  constexpr int kCams = 1 << 13, kObs = 1 << 16;
  ASSERT_LE(v.m, kCams);
  ASSERT_LE(v.nnz, kObs);
  ASSERT_EQ((sba::compute_u<T, kCams, kObs>(v.m, v.cam_ptr.data(), A.data(), U.data())), sba::SbaStatus::kOk);
  ASSERT_EQ((sba::compute_w<T, kObs>(v.nnz, A.data(), B.data(), W.data())), sba::SbaStatus::kOk);
  ASSERT_EQ((sba::compute_eps_a<T, kCams, kObs>(v.m, v.cam_ptr.data(), A.data(), err.data(), ea.data())),
            sba::SbaStatus::kOk);
  DeviceOptions o;
  o.backend = Backend::kCsim;
  CameraBlocksDevice<T> dev(o, CameraRunLayout{v.m, v.cam_ptr, v.obs_point});
  EXPECT_EQ(dev.calls(), 2) << "4500 cameras in calls of at most 4096";
  typedef sba::CameraBlocksWords<T> Wd;
  expect_problem_sized(dev, (Wd::kRecord + Wd::kBlock + 2 * Wd::kPointTerm) * std::size_t(v.nnz) + (Wd::kTile + Wd::kCamera) * std::size_t(v.m),
                       sizeof(int) * std::size_t(v.m));
  std::vector<T> tu(U.size(), T(-7)), tw(W.size(), T(-7)), te(ea.size(), T(-7));
  dev.run(A.data(), B.data(), err.data(), tu.data(), tw.data(), te.data());
  EXPECT_EQ(dev.bytes_moved_last_run(), dev.bytes_per_run()) << "the calls move what the plan predicts";
  for (std::size_t e = 0; e < U.size(); ++e) ASSERT_EQ(U[e], tu[e]) << "U of camera " << e / 81;
  for (std::size_t e = 0; e < W.size(); ++e) ASSERT_EQ(W[e], tw[e]) << "W of observation " << e / 27;
  for (std::size_t e = 0; e < ea.size(); ++e) ASSERT_EQ(ea[e], te[e]) << "eps_a of camera " << e / 9;
  EXPECT_EQ(dev.bytes_per_run().to_device, 4L * v.m + 64L * sba::CameraBlocksWords<T>::kRecord * v.nnz);
  // W also stays on the board for the Y-block top, in the top's words; the host copy holds the same W.
  std::vector<T> kept(W.size(), T(-7));
  sba::unpack_blocks<T, sba::kWBlock, 1>(v.nnz, dev.w_words().host(), kept.data());
  EXPECT_EQ(kept, W);
}

// The point blocks of more points than one call holds (9000 > 4096: 3 calls), from the point terms the
// camera-blocks top wrote, equal the flat kernels' V and eps_b to the bit.
template <class T>
void expect_point_blocks_equal_flat_kernels() {
  const ba::Visibility v = camera_runs_problem();
  const std::size_t nnz = static_cast<std::size_t>(v.nnz), n = static_cast<std::size_t>(v.n);
  const std::vector<T> A = blocks<T>(18 * nnz, 31), B = blocks<T>(6 * nnz, 32), err = blocks<T>(2 * nnz, 33);
  std::vector<T> V(9 * n), eb(3 * n);
  constexpr int kPoints = 1 << 14, kObs = 1 << 16;
  ASSERT_LE(v.n, kPoints);
  ASSERT_LE(v.nnz, kObs);
  ASSERT_EQ((sba::compute_v<T, kPoints, kObs>(v.n, v.point_ptr.data(), v.point_obs.data(), B.data(), V.data())),
            sba::SbaStatus::kOk);
  ASSERT_EQ((sba::compute_eps_b<T, kPoints, kObs>(v.n, v.point_ptr.data(), v.point_obs.data(), B.data(), err.data(),
                                                  eb.data())),
            sba::SbaStatus::kOk);
  DeviceOptions o;
  o.backend = Backend::kCsim;
  CameraBlocksDevice<T> cam(o, CameraRunLayout{v.m, v.cam_ptr, v.obs_point});
  std::vector<T> U(81 * static_cast<std::size_t>(v.m)), W(27 * nnz), ea(9 * static_cast<std::size_t>(v.m));
  cam.run(A.data(), B.data(), err.data(), U.data(), W.data(), ea.data());
  EXPECT_EQ(cam.bytes_moved_last_run(), cam.bytes_per_run()) << "the calls move what the plan predicts";
  PointBlocksDevice<T> dev(o, PointRunLayout{v.n, v.point_ptr, v.point_obs});
  EXPECT_EQ(dev.calls(), 3) << "9000 points in calls of at most 4096";
  expect_problem_sized(dev, sba::PointBlocksWords<T>::kTerm * std::size_t(v.nnz) + (sba::PointBlocksWords<T>::kV + 1) * std::size_t(v.n),
                       sizeof(int) * (std::size_t(v.n) + v.nnz));
  std::vector<T> tv(V.size(), T(-7)), te(eb.size(), T(-7));
  dev.run(cam.point_terms(), tv.data(), te.data());
  EXPECT_EQ(dev.bytes_moved_last_run(), dev.bytes_per_run()) << "the calls move what the plan predicts";
  for (std::size_t e = 0; e < V.size(); ++e) ASSERT_EQ(V[e], tv[e]) << "V of point " << e / 9;
  for (std::size_t e = 0; e < eb.size(); ++e) ASSERT_EQ(eb[e], te[e]) << "eps_b of point " << e / 3;
}

// The inverses of more points than one call holds (300000 > 262144: 2 calls), damped by the top as it reads
// V, equal the flat kernel's on the host-damped V* to the bit, in both damping modes; a block that is not
// positive definite after the damping makes run() report it, as the template's status does, without failing.
template <class T>
void expect_v_inverse_equal_flat_kernel(sba::DampingMode mode) {
  const int n = 300000;
  std::vector<T> v = blocks<T>(9 * static_cast<std::size_t>(n), 13);
  for (int i = 0; i < n; ++i)  // diagonally dominant: SPD
    for (int d = 0; d < 3; ++d) v[9 * static_cast<std::size_t>(i) + 4 * d] += T(4);
  const sba::Damping<T> damping = test_damping<T>(mode);
  const std::vector<T> vstar = damped<T, 3>(v, damping);
  std::vector<T> flat(v.size()), on_top(v.size(), T(-7));
  constexpr int kPoints = 1 << 19;
  ASSERT_EQ((sba::v_inverse<T, kPoints>(n, vstar.data(), flat.data())), sba::SbaStatus::kOk);
  DeviceOptions o;
  o.backend = Backend::kCsim;
  VInverseDevice<T> dev(o, n);
  EXPECT_EQ(dev.calls(), 2) << "300000 points in calls of at most 262144";
  EXPECT_TRUE(dev.run(v.data(), damping, on_top.data()));
  EXPECT_EQ(dev.bytes_moved_last_run(), dev.bytes_per_run()) << "the calls move what the plan predicts";
  for (std::size_t e = 0; e < flat.size(); ++e) ASSERT_EQ(flat[e], on_top[e]) << "point " << e / 9;
  // -10 I stays negative definite under either damping here (it adds at most 0.375 to the diagonal).
  for (int e = 0; e < 9; ++e) v[9 * 270000 + e] = e % 4 == 0 ? T(-10) : T(0);
  EXPECT_FALSE(dev.run(v.data(), damping, on_top.data())) << "a block not positive definite in the second call";
}

TEST(DeviceVInverse, CallsOfTheFloatTopEqualTheFlatKernelBitForBit) {
  for (const sba::DampingMode mode : {sba::DampingMode::kDiagonal, sba::DampingMode::kAdditive})
    expect_v_inverse_equal_flat_kernel<float>(mode);
}
TEST(DeviceVInverse, CallsOfTheDoubleTopEqualTheFlatKernelBitForBit) {
  for (const sba::DampingMode mode : {sba::DampingMode::kDiagonal, sba::DampingMode::kAdditive})
    expect_v_inverse_equal_flat_kernel<double>(mode);
}

// The Y blocks of the same problem, in the same 2 camera runs, equal the flat kernel's to the bit.
template <class T>
void expect_y_blocks_equal_flat_kernel() {
  const ba::Visibility v = camera_runs_problem();
  const std::vector<T> w = blocks<T>(27 * static_cast<std::size_t>(v.nnz), 11), vinv = blocks<T>(9 * static_cast<std::size_t>(v.n), 12);
  std::vector<T> flat(w.size()), on_top(w.size(), T(-7));
  constexpr int kPoints = 1 << 14, kObs = 1 << 16;
  ASSERT_LE(v.n, kPoints);
  ASSERT_LE(v.nnz, kObs);
  ASSERT_EQ((sba::y_blocks<T, kPoints, kObs>(v.nnz, v.obs_point.data(), w.data(), vinv.data(), flat.data())),
            sba::SbaStatus::kOk);
  DeviceOptions o;
  o.backend = Backend::kCsim;
  YBlocksDevice<T> dev(o, CameraRunLayout{v.m, v.cam_ptr, v.obs_point});
  EXPECT_EQ(dev.calls(), 2) << "4500 cameras in runs of at most 4096";
  expect_problem_sized(dev, 2 * sba::YWords<T>::kBlock * std::size_t(v.nnz) + sba::YWords<T>::kVinv * std::size_t(v.n),
                       sizeof(int) * std::size_t(v.nnz));
  dev.run(w.data(), vinv.data(), on_top.data());
  EXPECT_EQ(dev.bytes_moved_last_run(), dev.bytes_per_run()) << "the calls move what the plan predicts";
  for (std::size_t e = 0; e < flat.size(); ++e) ASSERT_EQ(flat[e], on_top[e]) << "observation " << e / 27;
  // W read where the camera-blocks top left it, on the board (the same Y, W's words no longer sent, and Y
  // left there too, its host copy, which the S-tile packing reads, equal to the flat kernel's) or, when the
  // board cannot hold them, on the host (W sent as before).
  for (const Placement placement : {Placement::kBoard, Placement::kHost}) {
    YBlocksDevice<T> placed(o, CameraRunLayout{v.m, v.cam_ptr, v.obs_point}, placement);
    ResidentArray<AxiWord512<T>> w_words(o, sba::YWords<T>::kBlock * std::size_t(v.nnz), HostCopy::kKept, placement);
    sba::pack_blocks<T, sba::kWBlock, 1>(v.nnz, w.data(), w_words.host());
    std::fill(on_top.begin(), on_top.end(), T(-7));
    placed.run_resident(w_words, vinv.data(), on_top.data());
    EXPECT_EQ(placed.bytes_moved_last_run(), placed.bytes_per_run_resident()) << "the calls move what the plan predicts";
    for (std::size_t e = 0; e < flat.size(); ++e) ASSERT_EQ(flat[e], on_top[e]) << "observation " << e / 27 << ", W placed";
    std::vector<T> kept(flat.size());
    sba::unpack_blocks<T, sba::kWBlock, 1>(v.nnz, placed.y_words().host(), kept.data());
    EXPECT_EQ(kept, flat);
    EXPECT_EQ(placed.bytes_per_run().to_device - placed.bytes_per_run_resident().to_device,
              placement == Placement::kBoard ? static_cast<long>(w_words.bytes()) : 0L);
    EXPECT_EQ(placed.bytes_per_run_resident().from_device, static_cast<long>(placed.y_words().bytes())) << "Y comes back once";
  }
}

TEST(DeviceYBlocks, CallsOfTheFloatTopEqualTheFlatKernelBitForBit) { expect_y_blocks_equal_flat_kernel<float>(); }
TEST(DeviceYBlocks, CallsOfTheDoubleTopEqualTheFlatKernelBitForBit) { expect_y_blocks_equal_flat_kernel<double>(); }

TEST(DeviceCameraBlocks, CallsOfTheFloatTopEqualTheFlatKernelsBitForBit) {
  expect_camera_blocks_equal_flat_kernels<float>();
}
TEST(DeviceCameraBlocks, CallsOfTheDoubleTopEqualTheFlatKernelsBitForBit) {
  expect_camera_blocks_equal_flat_kernels<double>();
}

TEST(DevicePointBlocks, CallsOfTheFloatTopEqualTheFlatKernelsBitForBit) {
  expect_point_blocks_equal_flat_kernels<float>();
}
TEST(DevicePointBlocks, CallsOfTheDoubleTopEqualTheFlatKernelsBitForBit) {
  expect_point_blocks_equal_flat_kernels<double>();
}

TEST(DeviceERhs, CallsOfTheFloatTopEqualTheFlatKernelBitForBit) { expect_e_rhs_equal_flat_kernel<float>(); }
TEST(DeviceERhs, CallsOfTheDoubleTopEqualTheFlatKernelBitForBit) { expect_e_rhs_equal_flat_kernel<double>(); }

TEST(DeviceERhs, ACameraOverTheCallIsRefusedNamingIt) {
  const int n = 262145;
  std::vector<int> cam_ptr = {0, 3, 3 + n}, obs_point(3 + n, 0);
  try {
    plan_camera_runs(e_rhs_top_for(false, Part::kKc705).name, e_rhs_top_for(false, Part::kKc705).max_cameras, e_rhs_top_for(false, Part::kKc705).max_obs,
                     e_rhs_top_for(false, Part::kKc705).max_points, CameraRunLayout{2, cam_ptr, obs_point});
    FAIL() << "a camera of 262145 observations was accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), ExitCode::kDeviceUnavailable);
    EXPECT_NE(std::string(e.what()).find("camera 1 has 262145 observations"), std::string::npos) << e.what();
  }
}

// The back substitution of a problem of more points than one call holds (9000 > 4096), call after call of
// the shipped top, equals the flat kernel's over the whole problem to the bit: each point's terms are
// summed in the same order, and the cut into calls changes no sum.
template <class T>
void expect_back_sub_equal_flat_kernel() {
  const ba::BalProblem p = banded(60, 9000, 6);
  const ba::Visibility v = ba::build_visibility(p);
  const std::vector<T> w = blocks<T>(27 * static_cast<std::size_t>(v.nnz), 4), vinv = blocks<T>(9 * static_cast<std::size_t>(v.n), 5);
  const std::vector<T> eps_b = blocks<T>(3 * static_cast<std::size_t>(v.n), 6), da = blocks<T>(9 * static_cast<std::size_t>(v.m), 7);
  std::vector<T> flat(3 * static_cast<std::size_t>(v.n)), on_top(flat.size(), T(-7));
  constexpr int kCams = 64, kPoints = 1 << 14, kObs = 1 << 17;
  ASSERT_LE(v.m, kCams);
  ASSERT_LE(v.n, kPoints);
  ASSERT_LE(v.nnz, kObs);
  ASSERT_EQ((sba::back_substitution<T, kPoints, kCams, kObs>(v.n, v.point_ptr.data(), v.point_obs.data(),
                                                             v.obs_camera.data(), w.data(), vinv.data(), eps_b.data(),
                                                             da.data(), flat.data())),
            sba::SbaStatus::kOk);
  DeviceOptions o;
  o.backend = Backend::kCsim;
  BackSubDevice<T> dev(o, BackSubLayout{v.m, v.n, v.point_ptr, v.point_obs, v.obs_camera});
  EXPECT_EQ(dev.calls(), 3) << "9000 points in calls of at most 4096";
  typedef sba::BackSubWords<T> Wd;
  expect_problem_sized(dev, Wd::kBlock * std::size_t(v.nnz) + (Wd::kPoint + 1) * std::size_t(v.n) + Wd::kCamera * std::size_t(v.m),
                       sizeof(int) * std::size_t(v.n) + sizeof(sba::BackSubTerm) * std::size_t(v.nnz));
  dev.run(w.data(), vinv.data(), eps_b.data(), da.data(), on_top.data());
  EXPECT_EQ(dev.bytes_moved_last_run(), dev.bytes_per_run()) << "the calls move what the plan predicts";
  for (std::size_t e = 0; e < flat.size(); ++e) ASSERT_EQ(flat[e], on_top[e]) << "point " << e / 3;
  EXPECT_GT(dev.bytes_per_run().to_device, 27L * static_cast<long>(sizeof(T)) * v.nnz);
  EXPECT_EQ(dev.bytes_per_run().from_device, 64L * v.n);
}

TEST(DeviceBackSub, CallsOfTheFloatTopEqualTheFlatKernelBitForBit) { expect_back_sub_equal_flat_kernel<float>(); }
TEST(DeviceBackSub, CallsOfTheDoubleTopEqualTheFlatKernelBitForBit) { expect_back_sub_equal_flat_kernel<double>(); }

TEST(DeviceBackSub, CallsCoverEveryPointOnceWithinTheMaxima) {
  const ba::Visibility v = ba::build_visibility(banded(60, 9000, 6));
  const BackSubTop& top = back_sub_top_for(false, Part::kKc705);
  const std::vector<BackSubCallPlan> plan = plan_back_sub_calls(top, BackSubLayout{v.m, v.n, v.point_ptr, v.point_obs, v.obs_camera});
  int next = 0;
  for (const BackSubCallPlan& c : plan) {
    EXPECT_EQ(c.first_point, next);
    EXPECT_LE(static_cast<int>(c.counts.size()), top.max_points);
    EXPECT_LE(static_cast<int>(c.terms.size()), top.max_terms);
    EXPECT_EQ(c.w_obs.size(), c.terms.size());
    next += static_cast<int>(c.counts.size());
  }
  EXPECT_EQ(next, v.n);
}

TEST(DeviceBackSub, MoreCamerasThanTheDeltaAPortHoldsAreRefusedInOneLine) {
  const int m = 16385;
  std::vector<int> point_ptr = {0, 2}, point_obs = {0, 1}, obs_camera = {0, m - 1};
  try {
    plan_back_sub_calls(back_sub_top_for(true, Part::kKc705), BackSubLayout{m, 1, point_ptr, point_obs, obs_camera});
    FAIL() << "16385 cameras were accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), ExitCode::kDeviceUnavailable);
    EXPECT_NE(std::string(e.what()).find("16385 cameras, more than the 16384"), std::string::npos) << e.what();
  }
}

TEST(DeviceSTile, BundleAdjustmentOnCsimMatchesTheTemplate) {
  const ba::BalProblem p = banded(150, 3000, 4);
  for (const bool single : {false, true}) {
    ba::BaOptions t;
    t.use_float = single;
    t.max_iterations = 20;
    ba::BaOptions c = t;
    c.device.backend = Backend::kCsim;
    const ba::BaResult a = ba::bundle_adjust(p, t), b = ba::bundle_adjust(p, c);
    SCOPED_TRACE(single ? "float" : "double");
    EXPECT_EQ(b.backend, "csim");
    EXPECT_EQ(b.s_tile_use.top, single ? "sba_stile_ii4_float_c64" : "sba_stile_ii13_double_c64");
    EXPECT_GE(b.s_tile_use.calls, 3);
    EXPECT_GT(b.s_tile_use.to_device_bytes, 0);
    EXPECT_EQ(b.jacobian_use.top, single ? "sba_jacobian_float_c4096" : "sba_jacobian_double_c4096");
    EXPECT_EQ(b.jacobian_use.calls, 1);
    EXPECT_GT(b.jacobian_use.from_device_bytes, 0);
    EXPECT_EQ(b.camera_blocks_use.top, single ? "sba_camblocks_float_c4096" : "sba_camblocks_double_c4096");
    EXPECT_EQ(b.camera_blocks_use.calls, 1);
    EXPECT_GT(b.camera_blocks_use.to_device_bytes, 0);
    EXPECT_EQ(b.point_blocks_use.top, single ? "sba_ptblocks_float_p4096" : "sba_ptblocks_double_p4096");
    EXPECT_EQ(b.point_blocks_use.calls, 1) << "3000 points and their 12000 observations fit one call";
    EXPECT_EQ(b.v_inverse_use.top, single ? "sba_vinv_float_p262144" : "sba_vinv_double_p262144");
    EXPECT_EQ(b.v_inverse_use.calls, 1);
    EXPECT_EQ(b.y_use.top, single ? "sba_yblocks_float_o262144" : "sba_yblocks_double_o262144");
    EXPECT_EQ(b.y_use.calls, 1);
    EXPECT_EQ(b.e_rhs_use.top, single ? "sba_erhs_float_c4096" : "sba_erhs_double_c4096");
    EXPECT_EQ(b.e_rhs_use.calls, 1);
    EXPECT_EQ(b.back_sub_use.top, single ? "sba_backsub_float_p4096" : "sba_backsub_double_p4096");
    EXPECT_EQ(b.back_sub_use.calls, 1) << "3000 points and their 12000 observations fit one call";
    EXPECT_GT(b.back_sub_use.to_device_bytes, 0);
    EXPECT_LT(b.final_cost, 0.5 * b.initial_cost);
    EXPECT_NEAR(b.final_cost, a.final_cost, (single ? 1e-5 : 1e-9) * a.final_cost);
  }
}

// The whole iteration through the tops on a problem no single call holds (4500 cameras, more than a camera
// run's 4096; 9000 points, more than a point run's 4096; and the S-tile tops' 64 cameras): every top but
// the inverses (262144 points per call) takes several calls, and the run matches the template's with the
// same solver as above. The problem has more parameters (67500) than residuals (45082), so its reduced
// system is ill-conditioned: in float, whether a step after the first accepted one fails depends on the
// roundings (the S tiles' lanes differ between TermII 4 and the template's TermII 1), so float is compared
// over the first three LM steps (two rejected, one accepted), double over five.
TEST(DeviceSTile, BundleAdjustmentAcrossCallsOnCsimMatchesTheTemplate) {
  ba::SyntheticOptions so;
  so.cameras = 4500;
  so.points = 9000;
  so.seed = 8;
  so.min_views = 2;
  so.max_views = 3;
  const ba::BalProblem p = ba::make_synthetic(so).initial;
  for (const bool single : {false, true}) {
    ba::BaOptions t;
    t.use_float = single;
    t.max_iterations = single ? 3 : 5;
    t.solver = ba::SolverKind::kSparse;  // what auto picks when the S tiles run on a top
    ba::BaOptions c = t;
    c.device.backend = Backend::kCsim;
    const ba::BaResult a = ba::bundle_adjust(p, t), b = ba::bundle_adjust(p, c);
    SCOPED_TRACE(single ? "float" : "double");
    for (const ba::TopUse* u : {&b.jacobian_use, &b.camera_blocks_use, &b.y_use, &b.e_rhs_use})
      EXPECT_EQ(u->calls, 2) << u->top << ": 4500 cameras in runs of at most 4096";
    for (const ba::TopUse* u : {&b.point_blocks_use, &b.back_sub_use})
      EXPECT_EQ(u->calls, 3) << u->top << ": 9000 points in runs of at most 4096";
    EXPECT_GE(b.s_tile_use.calls, 71) << "4500 cameras in calls of at most 64";
    EXPECT_EQ(b.v_inverse_use.calls, 1);
    EXPECT_EQ(b.iterations, a.iterations);
    EXPECT_LT(b.final_cost, 0.5 * b.initial_cost);
    EXPECT_NEAR(b.final_cost, a.final_cost, (single ? 1e-5 : 1e-9) * a.final_cost);
    // On a board whose memory cannot hold the records, W and Y beside the tops' arrays they go through the
    // host: the same calls on the same words (the same cost to the bit), the records crossing both ways
    // and W and Y sent up again.
    ba::BaOptions h = c;
    h.device.board_memory_bytes = 1L << 20;
    const ba::BaResult via_host = ba::bundle_adjust(p, h);
    EXPECT_EQ(via_host.final_cost, b.final_cost);
    EXPECT_EQ(via_host.iterations, b.iterations);
    const long nnz = static_cast<long>(p.observations.size() / 2), word = 64;
    EXPECT_EQ(via_host.jacobian_use.from_device_bytes - b.jacobian_use.from_device_bytes,
              nnz * word * (single ? sba::CameraBlocksWords<float>::kRecord : sba::CameraBlocksWords<double>::kRecord));
    EXPECT_EQ(via_host.camera_blocks_use.to_device_bytes - b.camera_blocks_use.to_device_bytes,
              via_host.jacobian_use.from_device_bytes - b.jacobian_use.from_device_bytes);
    EXPECT_GT(via_host.y_use.to_device_bytes, b.y_use.to_device_bytes);
    EXPECT_GT(via_host.e_rhs_use.to_device_bytes, b.e_rhs_use.to_device_bytes);
    // The report's link totals are the steps' sums, and say what stayed on the board.
    const nlohmann::json link = ba::hw_model_json(b)["link"], link_host = ba::hw_model_json(via_host)["link"];
    long up = 0;
    int calls = 0;
    for (const ba::TopUse* u : {&b.jacobian_use, &b.camera_blocks_use, &b.point_blocks_use, &b.v_inverse_use, &b.y_use,
                                &b.s_tile_use, &b.e_rhs_use, &b.back_sub_use})
      up += u->to_device_bytes, calls += u->calls;
    EXPECT_EQ(link["to_device_bytes_per_step"], up);
    EXPECT_EQ(link["calls_per_step"], calls);
    EXPECT_EQ(link["kept_on_board"], "the Jacobian records, W and Y");
    EXPECT_EQ(link_host["kept_on_board"], "nothing (the board cannot hold them)");
    EXPECT_GT(link_host["transfer_ms_per_step"].get<double>(), link["transfer_ms_per_step"].get<double>());
    EXPECT_TRUE(ba::hw_model_json(a)["link"].is_null()) << "the template backend moves nothing";
  }
}

}  // namespace
}  // namespace lmhls::device
