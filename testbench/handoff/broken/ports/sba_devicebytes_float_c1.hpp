// Port-demand fixture sba_devicebytes_float_c1 (see README.md).
#pragma once
namespace fixture {
constexpr int kTermII = 2;
constexpr int kAxiBits_gmem_y = 32;
constexpr int kAxiWords_gmem_y_FixtureTerms = 1;
constexpr int kAxiII_gmem_y_FixtureTerms = kTermII;
constexpr int kAxiBits_gmem_w = 32;
constexpr int kAxiWords_gmem_w_FixtureTerms = 1;
constexpr int kAxiII_gmem_w_FixtureTerms = kTermII;
constexpr int kYDepth = 1728;
constexpr int kWDepth = 1728;
constexpr long kDeviceBytes = kYDepth * (kAxiBits_gmem_y / 8L);
}  // namespace fixture
extern "C" float sba_devicebytes_float_c1(int n, const float y[64 * 27], const float w[64 * 27]);
