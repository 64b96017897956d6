// The packed camera blocks (the camera-blocks tops' form) against the flat kernels: U_j, eps_a_j and W_ij
// from one pass over the Jacobian records, to the bit (the same products, the template's lanes and fold),
// with padding lanes 0; a size over a maximum writes nothing.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "hls/sba/camera_blocks.hpp"
#include "hls/sba/gradients.hpp"
#include "hls/sba/normal_blocks.hpp"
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

  std::vector<AxiWord512<T>> jac(kObs * Wd::kRecord), w(kObs * Wd::kBlock), u(kCams * Wd::kTile),
      epsa(kCams * Wd::kCamera);
  pack_jacobian_records<T>(0, nnz, A.data(), B.data(), eps.data(), jac.data());
  auto run = [&](int m, const std::vector<int>& c) {
    return camera_blocks_packed<T, kCams, kObs>(m, c.data(), jac.data(), w.data(), u.data(), epsa.data());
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
  // Refusals: nothing written.
  for (auto* v : {&w, &u, &epsa})
    for (auto& word : *v)
      for (auto& x : word.v) x = T(-3);
  EXPECT_EQ(run(kCams + 1, counts), SbaStatus::kTooLarge);
  std::vector<int> over = counts;
  over[0] = kObs - nnz + counts[0] + 1;
  EXPECT_EQ(run(kCams, over), SbaStatus::kTooLarge);
  std::vector<int> negative = counts;
  negative[3] = -1;
  EXPECT_EQ(run(kCams, negative), SbaStatus::kTooLarge);
  for (auto* v : {&w, &u, &epsa})
    for (const auto& word : *v)
      for (T x : word.v) ASSERT_EQ(x, T(-3));
}

TEST(CameraBlocksPacked, MatchesFlatKernelsFloat) { packed_camera_blocks_match_flat<float>(); }
TEST(CameraBlocksPacked, MatchesFlatKernelsDouble) { packed_camera_blocks_match_flat<double>(); }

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
