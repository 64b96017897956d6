// Findings of the fuzzers, each pinned by name (the raw inputs also replay as fuzz_replay.<harness> from
// fuzz/regressions/). See docs/reliability.md for the table.
#include <gtest/gtest.h>

#include "host/ba/bal_problem.hpp"
#include "host/common/errors.hpp"

namespace lmhls {
namespace {

// fuzz_bal: "10 1000 1999999999999991000": the minimum-size estimate 8 k + ... overflowed a long long
// (UBSan: signed integer overflow) before the observation count was checked against its maximum.
TEST(FuzzFindings, BalHugeObservationCountNoOverflow) {
  try {
    ba::parse_bal("10 1000 1999999999999991000 1\r1.9991000 1\r", "huge.bal");
    FAIL() << "accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), ExitCode::kInputMalformed);
    EXPECT_NE(std::string(e.what()).find("exceeds the supported maximum"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace lmhls
