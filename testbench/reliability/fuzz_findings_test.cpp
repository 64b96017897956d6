// Findings of the fuzzers, each pinned by name (the raw inputs also replay as fuzz_replay.<harness> from
// fuzz/regressions/). See docs/reliability.md for the table.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <cstdint>
#include <fstream>

#include "host/ba/bal_problem.hpp"
#include "host/ba/bundle_adjuster.hpp"
#include "host/ba/synthetic.hpp"
#include "host/colmap/colmap_database.hpp"
#include "host/colmap/colmap_model.hpp"
#include "host/common/errors.hpp"
#include "testbench/common/temp_dir.hpp"

namespace lmhls {
namespace {

// The message of the UserError `f` throws (empty if it does not throw one).
template <class F>
std::string error_of(F&& f, ExitCode& code) {
  try {
    f();
  } catch (const UserError& e) {
    code = e.code();
    return e.what();
  }
  return "";
}

bool printable_line(const std::string& s) { return !s.empty() && terminal_safe(s); }

void write(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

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

// fuzz_colmap_model: an unknown camera model name in cameras.txt was quoted raw, control bytes and all.
// fuzz_ba_kernel, long run: every squared residual finite, their sum not. Two observations 1.3e154 px
// off give squares of 1.7e308 each and an infinite cost; the kernels checked only each term, so the
// adjuster started from an infinite cost, reported max_iterations and returned a result whose cost is
// inf. projection_error now checks the sum too (kCostOverflow): with least squares the status is
// non_finite. A robust loss of the same finite errors is finite (Cauchy at 1 px: rho(1.7e308) = log(1 +
// 1.7e308) = 709), so that problem is adjusted (the fuzzer's short run in CI found the first version of
// the fix refusing it: fuzz/regressions/ba_kernel/robust_cost_finite_where_squares_overflow.bin).
TEST(FuzzFindings, BaCostSumOverflowIsNonFiniteForLeastSquaresOnly) {
  ba::SyntheticOptions so;
  so.cameras = 2;
  so.points = 5;
  so.seed = 7;
  ba::BalProblem p = ba::make_synthetic(so).initial;
  p.observations[0] = p.observations[2] = 1.3e154;
  ba::BaOptions o;
  o.max_iterations = 3;
  const ba::BaResult r = ba::bundle_adjust(p, o);
  EXPECT_STREQ(ba::status_name(r.status), "non_finite");
  EXPECT_EQ(r.non_finite_reason.rfind("the cost at the initial parameters is not finite", 0), 0u) << r.non_finite_reason;
  EXPECT_EQ(r.iterations, 0);
  o.loss = RobustLoss::kCauchy;
  const ba::BaResult c = ba::bundle_adjust(p, o);
  EXPECT_STRNE(ba::status_name(c.status), "non_finite") << c.non_finite_reason;
  EXPECT_TRUE(std::isfinite(c.initial_cost) && std::isfinite(c.final_cost)) << c.initial_cost << " " << c.final_cost;
  EXPECT_LE(c.final_cost, c.initial_cost);
}

TEST(FuzzFindings, ColmapModelUnknownCameraNameEscaped) {
  test::TempDir dir("fuzz_colmap_name");
  write(dir / "cameras.txt", "1 SIMPLE\x01\x1b[2J 640 480 500 320 240\n");
  write(dir / "images.txt", "");
  write(dir / "points3D.txt", "");
  ExitCode code{};
  const std::string what = error_of([&] { colmap::read_model(dir.str()); }, code);
  EXPECT_EQ(code, ExitCode::kInputMalformed);
  EXPECT_TRUE(printable_line(what)) << what;
  EXPECT_NE(what.find("unknown camera model 'SIMPLE\\x01\\x1B[2J'"), std::string::npos) << what;
}

// fuzz_colmap_model: an image name read from images.txt kept a trailing CR when its line ended in CR CR LF
// (only one CR goes with the line end); write_model wrote it back with LF, and the next read lost the CR,
// so `lmhls ba --out` changed the name. Trailing white space is now trimmed, as COLMAP trims its lines.
TEST(FuzzFindings, ColmapModelTextNameTrailingWhiteSpaceTrimmed) {
  test::TempDir dir("fuzz_colmap_cr");
  write(dir / "cameras.txt", "1 SIMPLE_PINHOLE 640 480 500 320 240\r\n");
  write(dir / "images.txt", "1 1 0 0 0 0 0 0 1 a b.png \t\r\r\n\r\n");
  write(dir / "points3D.txt", "");
  const colmap::Model m = colmap::read_model(dir.str());
  EXPECT_EQ(m.images.at(1).name, "a b.png");
  colmap::write_model(m, dir / "out", false);
  EXPECT_EQ(colmap::read_model(dir / "out").images.at(1).name, "a b.png");
}

// Found writing fuzz_colmap_model's consistency properties: the binary reader accepted what the text reader
// refuses (a non-finite point error, an image without a name), and both accepted a point whose id is
// kNoPoint, whose track "refers back" to 2D points that have no 3D point. Inputs in
// fuzz/regressions/colmap_model/. Here the binary form, one record changed in a valid model.
TEST(FuzzFindings, ColmapModelBinaryRefusesWhatTextRefuses) {
  auto u64 = [](std::uint64_t v) { return std::string(reinterpret_cast<const char*>(&v), 8); };
  auto f64 = [](double v) { return std::string(reinterpret_cast<const char*>(&v), 8); };
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  // One SIMPLE_PINHOLE camera, one image with one 2D point, one point seen there.
  const std::string cameras = u64(1) + u32(1) + u32(0) + u64(640) + u64(480) + f64(500) + f64(320) + f64(240);
  auto images = [&](const std::string& name, std::uint64_t point) {
    return u64(1) + u32(1) + f64(1) + f64(0) + f64(0) + f64(0) + f64(0) + f64(0) + f64(0) + u32(1) + name +
           std::string(1, '\0') + u64(1) + f64(10) + f64(20) + u64(point);
  };
  auto points = [&](std::uint64_t id, double error) {
    return u64(1) + u64(id) + f64(0) + f64(0) + f64(5) + std::string("\x01\x02\x03") + f64(error) + u64(1) + u32(1) + u32(0);
  };
  struct Case {
    std::string images, points, why;
  } cases[] = {
      {images("a.png", 7), points(7, std::nan("")), "non-finite value"},
      {images("", 7), points(7, 0.5), "image 1 without a name"},
      {images("a.png", colmap::kNoPoint), points(colmap::kNoPoint, 0.5), "is the 'no 3D point' marker"},
  };
  for (const Case& c : cases) {
    test::TempDir dir("fuzz_colmap_binary");
    write(dir / "cameras.bin", cameras);
    write(dir / "images.bin", c.images);
    write(dir / "points3D.bin", c.points);
    ExitCode code{};
    const std::string what = error_of([&] { colmap::read_model(dir.str()); }, code);
    EXPECT_EQ(code, ExitCode::kInputMalformed) << c.why;
    EXPECT_NE(what.find(c.why), std::string::npos) << what;
    EXPECT_NE(what.find(dir.str()), std::string::npos) << what;
  }
  // The same model with a valid record reads (the test's encoding is right).
  test::TempDir dir("fuzz_colmap_binary");
  write(dir / "cameras.bin", cameras);
  write(dir / "images.bin", images("a.png", 7));
  write(dir / "points3D.bin", points(7, 0.5));
  EXPECT_EQ(colmap::read_model(dir.str()).points.at(7).track.size(), 1u);
}

// A database file at `path` made by running `sql` on a new SQLite database; false if SQLite refused it.
bool make_database(const std::string& path, const char* sql) {
  sqlite3* h = nullptr;
  const bool ok = sqlite3_open(path.c_str(), &h) == SQLITE_OK && sqlite3_exec(h, sql, nullptr, nullptr, nullptr) == SQLITE_OK;
  sqlite3_close(h);
  return ok;
}

// fuzz_colmap_database: SQLite's message for a corrupt schema quotes the schema text of the file
// ("malformed database schema (cameras) - unrecognized token: \"\x01\""); it reached the user raw.
TEST(FuzzFindings, ColmapDatabaseSchemaMessageEscaped) {
  test::TempDir dir("fuzz_colmap_schema");
  const std::string db = dir / "database.db";
  ASSERT_TRUE(make_database(db, "CREATE TABLE cameras(a); PRAGMA writable_schema=ON;"
                                 "UPDATE sqlite_master SET sql='CREATE TABLE cameras(a'||char(1)||')' WHERE name='cameras';"));
  ExitCode code{};
  const std::string what = error_of([&] { colmap::Database d(db); }, code);
  EXPECT_EQ(code, ExitCode::kInputMalformed);
  EXPECT_TRUE(printable_line(what)) << what;
  EXPECT_NE(what.find(db + ": malformed database schema (cameras)"), std::string::npos) << what;
  EXPECT_NE(what.find("\\x01"), std::string::npos) << what;
}

// Found reading the database reader while writing fuzz_colmap_database: PRAGMA table_info describes a view
// as it does a table, so a "database" whose cameras table was a view passed the schema check, and a view can
// be an endless recursive query (`colmap verify` then collected camera rows until memory ran out). A
// one-row view shows it without the hang: refused as not a COLMAP database.
TEST(FuzzFindings, ColmapDatabaseViewInsteadOfTableRefused) {
  test::TempDir dir("fuzz_colmap_view");
  const std::string db = dir / "database.db";
  ASSERT_TRUE(make_database(db, "CREATE VIEW Cameras AS SELECT 1 AS camera_id, 0 AS model, 10 AS width, 10 AS height,"
                                 " NULL AS params, 0 AS prior_focal_length;"));
  ExitCode code{};
  const std::string what = error_of([&] { colmap::Database d(db); }, code);
  EXPECT_EQ(code, ExitCode::kInputMalformed);
  EXPECT_NE(what.find(db + ": not a COLMAP database ('cameras' is a view, not a table)"), std::string::npos) << what;
}

}  // namespace
}  // namespace lmhls
