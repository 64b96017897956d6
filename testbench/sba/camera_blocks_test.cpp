// The packed camera and point blocks (the camera-blocks and point-blocks tops' forms) against the flat
// kernels: U_j, eps_a_j and W_ij from one pass over the Jacobian records, then V_i and eps_b_i from the point
// terms that pass writes, to the bit (the same products, the template's lanes and fold, each point's sum in
// its list's order), with padding lanes 0; a size over a maximum writes nothing.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "hls/sba/camera_blocks.hpp"
#include "hls/sba/gradients.hpp"
#include "hls/sba/normal_blocks.hpp"
#include "hls/sba/point_blocks.hpp"
#include "hls/sba/s_tile_engine.hpp"

namespace lmhls::sba {
namespace {

template <class T>
void packed_camera_blocks_match_flat() {
  constexpr int kCams = 6, kObs = 400;
  typedef CameraBlocksWords<T> Wd;
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  // Uneven cameras: one sees nothing, one more observations than lanes x 20, the rest a few.
  const std::vector<int> counts = {7, 0, 131, 1, 23, 64};
  std::vector<int> cam_ptr{0};
  for (int c : counts) cam_ptr.push_back(cam_ptr.back() + c);
  const int nnz = cam_ptr.back();
  std::vector<T> A(kABlock * kObs), B(kBBlock * kObs), eps(kMnp * kObs);
  for (auto* v : {&A, &B, &eps})
    for (auto& x : *v) x = T(val(rng));
  std::vector<T> U(kUBlock * kCams, T(0)), W(kWBlock * kObs, T(0)), ea(kCnp * kCams, T(0));
  ASSERT_EQ((compute_u<T, kCams, kObs>(kCams, cam_ptr.data(), A.data(), U.data())), SbaStatus::kOk);
  ASSERT_EQ((compute_w<T, kObs>(nnz, A.data(), B.data(), W.data())), SbaStatus::kOk);
  ASSERT_EQ((compute_eps_a<T, kCams, kObs>(kCams, cam_ptr.data(), A.data(), eps.data(), ea.data())), SbaStatus::kOk);

  std::vector<AxiWord512<T>> jac(kObs * Wd::kRecord), w(kObs * Wd::kBlock), pt(kObs * Wd::kPointTerm),
      u(kCams * Wd::kTile), epsa(kCams * Wd::kCamera);
  pack_jacobian_records<T>(0, nnz, A.data(), B.data(), eps.data(), jac.data());
  auto run = [&](int m, const std::vector<int>& c) {
    return camera_blocks_packed<T, kCams, kObs>(m, c.data(), jac.data(), w.data(), pt.data(), u.data(), epsa.data());
  };
  ASSERT_EQ(run(kCams, counts), SbaStatus::kOk);
  std::vector<T> pu(kUBlock * kCams, T(0)), pw(kWBlock * kObs, T(0)), pe(kCnp * kCams, T(0));
  unpack_blocks<T, kUBlock, kCams>(kCams, u.data(), pu.data());
  unpack_blocks<T, kWBlock, kObs>(nnz, w.data(), pw.data());
  unpack_blocks<T, kCnp, kCams>(kCams, epsa.data(), pe.data());
  EXPECT_EQ(pu, U);
  EXPECT_EQ(pw, W);
  EXPECT_EQ(pe, ea);
  for (int j = 0; j < kCams; ++j) {
    for (int e = kUBlock; e < Wd::kTile * Wd::kLanes; ++e)
      EXPECT_EQ(u[Wd::kTile * j + e / Wd::kLanes].v[e % Wd::kLanes], T(0)) << "padding lanes of U";
    for (int e = kCnp; e < Wd::kCamera * Wd::kLanes; ++e)
      EXPECT_EQ(epsa[Wd::kCamera * j + e / Wd::kLanes].v[e % Wd::kLanes], T(0)) << "padding lanes of eps_a";
  }
  for (int o = 0; o < nnz; ++o)
    for (int e = kWBlock; e < Wd::kBlock * Wd::kLanes; ++e)
      EXPECT_EQ(w[Wd::kBlock * o + e / Wd::kLanes].v[e % Wd::kLanes], T(0)) << "padding lanes of W";
  // The point terms: B^T B's upper triangle and B^T eps, each the flat kernels' term.
  std::vector<T> got(kPointTermScalars * nnz);
  unpack_blocks<T, kPointTermScalars, kObs>(nnz, pt.data(), got.data());
  for (int o = 0; o < nnz; ++o) {
    T want[kPointTermScalars];
    const GramUpperTerm<T, kPnp> gram = {B.data()};
    const GradientTerm<T, kPnp> grad = {B.data(), eps.data()};
    gram(o, want);
    grad(o, want + kVUpper);
    for (int e = 0; e < kPointTermScalars; ++e) ASSERT_EQ(got[kPointTermScalars * o + e], want[e]) << o << " " << e;
  }
  // Refusals: nothing written.
  for (auto* v : {&w, &pt, &u, &epsa})
    for (auto& word : *v)
      for (auto& x : word.v) x = T(-3);
  EXPECT_EQ(run(kCams + 1, counts), SbaStatus::kTooLarge);
  std::vector<int> over = counts;
  over[0] = kObs - nnz + counts[0] + 1;
  EXPECT_EQ(run(kCams, over), SbaStatus::kTooLarge);
  std::vector<int> negative = counts;
  negative[3] = -1;
  EXPECT_EQ(run(kCams, negative), SbaStatus::kTooLarge);
  for (auto* v : {&w, &pt, &u, &epsa})
    for (const auto& word : *v)
      for (T x : word.v) ASSERT_EQ(x, T(-3));
}

TEST(CameraBlocksPacked, MatchesFlatKernelsFloat) { packed_camera_blocks_match_flat<float>(); }
TEST(CameraBlocksPacked, MatchesFlatKernelsDouble) { packed_camera_blocks_match_flat<double>(); }

template <class T>
void packed_point_blocks_match_flat() {
  constexpr int kPoints = 40, kObs = 300;
  typedef PointBlocksWords<T> Wd;
  std::mt19937 rng(43);
  std::uniform_real_distribution<double> val(-1.0, 1.0);
  // Lists of uneven length (point 5 seen by nobody, point 9 by 17 observations), observations numbered in
  // an order unrelated to the points' (CCS order of some cameras).
  std::vector<int> point_ptr{0}, point_obs;
  std::vector<int> order(kObs);
  for (int o = 0; o < kObs; ++o) order[o] = o;
  std::shuffle(order.begin(), order.end(), rng);
  int next = 0;
  for (int i = 0; i < kPoints; ++i) {
    const int len = i == 5 ? 0 : i == 9 ? 17 : 1 + static_cast<int>(rng() % 6);
    for (int k = 0; k < len; ++k) point_obs.push_back(order[next++]);
    point_ptr.push_back(static_cast<int>(point_obs.size()));
  }
  const int nnz = kObs;
  std::vector<T> B(kBBlock * kObs), eps(kMnp * kObs);
  for (auto* x : {&B, &eps})
    for (auto& y : *x) y = T(val(rng));
  std::vector<T> V(kVBlock * kPoints, T(0)), eb(kPnp * kPoints, T(0));
  ASSERT_EQ((compute_v<T, kPoints, kObs>(kPoints, point_ptr.data(), point_obs.data(), B.data(), V.data())),
            SbaStatus::kOk);
  ASSERT_EQ((compute_eps_b<T, kPoints, kObs>(kPoints, point_ptr.data(), point_obs.data(), B.data(), eps.data(),
                                            eb.data())),
            SbaStatus::kOk);
  // The point terms as the camera blocks write them (one camera of every observation; A is not read here).
  typedef CameraBlocksWords<T> Cw;
  std::vector<T> A(kABlock * kObs, T(0));
  std::vector<AxiWord512<T>> jac(kObs * Cw::kRecord), w(kObs * Cw::kBlock), pt(kObs * Cw::kPointTerm), u(Cw::kTile),
      ea(Cw::kCamera);
  pack_jacobian_records<T>(0, nnz, A.data(), B.data(), eps.data(), jac.data());
  const int all = nnz;
  ASSERT_EQ((camera_blocks_packed<T, 1, kObs>(1, &all, jac.data(), w.data(), pt.data(), u.data(), ea.data())),
            SbaStatus::kOk);
  std::vector<int> counts(kPoints), terms(kObs);
  const int L = point_block_lanes<T, Kintex7Fpu200<T>>();
  ASSERT_EQ(pack_point_block_terms(0, kPoints, L, point_ptr.data(), point_obs.data(), counts.data(), terms.data()),
            point_ptr.back());
  std::vector<AxiWord512<T>> v(kPoints * Wd::kV), e(kPoints * Wd::kOut);
  auto run = [&](int n, const std::vector<int>& c, const std::vector<int>& t) {
    return point_blocks_packed<T, kPoints, kObs, kObs>(n, c.data(), t.data(), pt.data(), v.data(), e.data());
  };
  ASSERT_EQ(run(kPoints, counts, terms), SbaStatus::kOk);
  std::vector<T> pv(V.size(), T(-1)), pe(eb.size(), T(-1));
  unpack_blocks<T, kVBlock, kPoints>(kPoints, v.data(), pv.data());
  unpack_blocks<T, kPnp, kPoints>(kPoints, e.data(), pe.data());
  EXPECT_EQ(pv, V);
  EXPECT_EQ(pe, eb);
  for (int i = 0; i < kPoints; ++i)
    for (int k = kVBlock; k < Wd::kV * Wd::kLanes; ++k)
      EXPECT_EQ(v[Wd::kV * i + k / Wd::kLanes].v[k % Wd::kLanes], T(0)) << "padding lanes of V";
  // Refusals and a bad record.
  for (auto* x : {&v, &e})
    for (auto& word : *x)
      for (auto& y : word.v) y = T(-3);
  EXPECT_EQ(run(kPoints + 1, counts, terms), SbaStatus::kTooLarge);
  std::vector<int> over = counts;
  over[0] += 1;
  over[0] += kObs - point_ptr.back();
  EXPECT_EQ(run(kPoints, over, terms), SbaStatus::kTooLarge) << "the counts sum past MaxTerms";
  for (auto* x : {&v, &e})
    for (const auto& word : *x)
      for (T y : word.v) ASSERT_EQ(y, T(-3));
  std::vector<int> bad = terms;
  bad[11] = kObs;
  EXPECT_EQ(run(kPoints, counts, bad), SbaStatus::kBadLayout);
}

TEST(PointBlocksPacked, MatchesFlatKernelsFloat) { packed_point_blocks_match_flat<float>(); }
TEST(PointBlocksPacked, MatchesFlatKernelsDouble) { packed_point_blocks_match_flat<double>(); }

TEST(CameraBlocksPacked, RecordsHoldBAndEpsInTheFirstWordInDouble) {
  EXPECT_EQ(kRecordScalars, 26);
  EXPECT_EQ(CameraBlocksWords<double>::kRecord, 4);
  EXPECT_EQ(CameraBlocksWords<float>::kRecord, 2);
  EXPECT_LE(kRecordA, AxiWord512<double>::kLanes) << "B and eps end within word 0";
  EXPECT_EQ(upper_index(0, 0, 9), 0);
  EXPECT_EQ(upper_index(0, 8, 9), 8);
  EXPECT_EQ(upper_index(1, 1, 9), 9);
  EXPECT_EQ(upper_index(8, 8, 9), 44);
}

}  // namespace
}  // namespace lmhls::sba
