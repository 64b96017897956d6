// Port-demand fixture sba_undeclared_float_c1 (see README.md).
#pragma once
namespace fixture {
constexpr int kTermII = 2;
constexpr int kAxiBits_gmem_blk = 32;
constexpr int kAxiWords_gmem_blk_FixtureTerms = 1;
constexpr int kAxiII_gmem_blk_FixtureTerms = kTermII;
}  // namespace fixture
extern "C" float sba_undeclared_float_c1(int n, const float y[64 * 27], const float w[64 * 27]);
