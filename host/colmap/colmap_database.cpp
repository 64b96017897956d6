#include "host/colmap/colmap_database.hpp"

#include <sqlite3.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>

#include "host/common/errors.hpp"
#include "host/common/input_file.hpp"

namespace lmhls::colmap {
namespace {

// SQLite's last error, escaped: its messages quote the file's own content (a corrupt schema gives
// "malformed database schema (NAME) - unrecognized token: \"...\"" with whatever bytes the file holds).
std::string sqlite_message(sqlite3* db) { return printable(sqlite3_errmsg(db), 400); }

// A prepared statement that finalises itself.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql, const std::string& name) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK)
      fail(ExitCode::kInputMalformed, name + ": " + sqlite_message(db) + " (in: " + sql + ")");
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return stmt_; }
  // SQLITE_ROW or SQLITE_DONE; anything else is an error of the file.
  int step(const std::string& name) {
    const int rc = sqlite3_step(stmt_);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE) fail(ExitCode::kInputMalformed, name + ": " + sqlite_message(db_));
    return rc;
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// Tables and the columns lmhls relies on; qvec / tvec of two_view_geometries are optional (added in 3.7).
const std::vector<std::pair<std::string, std::vector<std::string>>>& required_schema() {
  static const std::vector<std::pair<std::string, std::vector<std::string>>> schema = {
      {"cameras", {"camera_id", "model", "width", "height", "params", "prior_focal_length"}},
      {"images", {"image_id", "name", "camera_id"}},
      {"keypoints", {"image_id", "rows", "cols", "data"}},
      {"descriptors", {"image_id", "rows", "cols", "data"}},
      {"matches", {"pair_id", "rows", "cols", "data"}},
      {"two_view_geometries", {"pair_id", "rows", "cols", "data", "config", "F", "E", "H"}},
  };
  return schema;
}

void bind_blob(sqlite3_stmt* s, int col, const void* data, std::size_t bytes) {
  if (bytes == 0)
    sqlite3_bind_null(s, col);
  else
    sqlite3_bind_blob(s, col, data, static_cast<int>(bytes), SQLITE_TRANSIENT);
}

// Row-major 3x3 (COLMAP stores the transpose of Eigen's column-major storage, i.e. row-major).
void bind_matrix(sqlite3_stmt* s, int col, const Eigen::Matrix3d& M, bool empty) {
  double v[9];
  for (int k = 0; k < 9; ++k) v[k] = M(k / 3, k % 3);
  bind_blob(s, col, v, empty ? 0 : sizeof v);
}

}  // namespace

const char* config_name(int c) {
  switch (c) {
    case kUndefined: return "UNDEFINED";
    case kDegenerate: return "DEGENERATE";
    case kCalibrated: return "CALIBRATED";
    case kUncalibrated: return "UNCALIBRATED";
    case kPlanar: return "PLANAR";
    case kPanoramic: return "PANORAMIC";
    case kPlanarOrPanoramic: return "PLANAR_OR_PANORAMIC";
    case kWatermark: return "WATERMARK";
    case kMultiple: return "MULTIPLE";
    default: return "UNKNOWN";
  }
}

std::int64_t pair_id_of(std::int64_t a, std::int64_t b) {
  if (a > b) std::swap(a, b);
  return a * kMaxImageId + b;
}

void image_ids_of(std::int64_t pair_id, std::int64_t& a, std::int64_t& b) {
  b = pair_id % kMaxImageId;
  a = (pair_id - b) / kMaxImageId;
}

void Database::fail_sql(const std::string& what) const {
  fail(ExitCode::kInputMalformed, name_ + ": " + what + ": " + sqlite_message(db_));
}

Database::Database(const std::string& path) : name_(printable(path, 400)) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(ExitCode::kInputMissing, name_ + ": no such file");
  if (!std::filesystem::is_regular_file(path, ec)) fail(ExitCode::kInputMissing, name_ + ": not a regular file");
  // READWRITE without CREATE: never creates a database where there was none.
  if (sqlite3_open_v2(path.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite_message(db_) : "cannot open";
    sqlite3_close(db_);
    db_ = nullptr;
    fail(ExitCode::kInputMissing, name_ + ": cannot open as an SQLite database: " + why);
  }
  sqlite3_busy_timeout(db_, 10000);
  try {
    {
      // An intact file first: quick_check reads every page (O(size), about 1 s per GB).
      Statement check(db_, "PRAGMA quick_check", name_);
      if (check.step(name_) != SQLITE_ROW) fail_sql("integrity check returned nothing");
      const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(check.get(), 0));
      std::string result = text ? text : "";
      for (char& ch : result)
        if (ch == '\n') ch = ' ';  // one-line message
      if (result != "ok") fail(ExitCode::kInputMalformed, name_ + ": the SQLite file is corrupt (" + printable(result, 400) + ")");
    }
    for (const auto& [table, columns] : required_schema()) {
      {
        // Tables, not views or virtual tables: table_info describes a view's columns as well, and a view can
        // be any query, e.g. an endless recursive one whose rows read_cameras would collect until memory
        // runs out. (Names are case-insensitive in SQLite, hence NOCASE.)
        Statement kind(db_, "SELECT type, sql FROM sqlite_master WHERE name = '" + table + "' COLLATE NOCASE", name_);
        if (kind.step(name_) == SQLITE_ROW) {
          const auto* type = reinterpret_cast<const char*>(sqlite3_column_text(kind.get(), 0));
          const auto* sql = reinterpret_cast<const char*>(sqlite3_column_text(kind.get(), 1));
          const bool is_table = type && std::string(type) == "table";
          const bool is_virtual = sql && sqlite3_strnicmp(sql, "CREATE VIRTUAL", 14) == 0;
          if (!is_table || is_virtual)
            fail(ExitCode::kInputMalformed, name_ + ": not a COLMAP database ('" + table + "' is " +
                                                (is_virtual ? std::string("a virtual table") : "a " + printable(type ? type : "?")) +
                                                ", not a table)");
        }
      }
      Statement info(db_, "PRAGMA table_info(" + table + ")", name_);
      std::set<std::string> have;
      while (info.step(name_) == SQLITE_ROW) {
        const auto* name = reinterpret_cast<const char*>(sqlite3_column_text(info.get(), 1));
        if (name) have.insert(name);
      }
      if (have.empty())
        fail(ExitCode::kInputMalformed, name_ + ": not a COLMAP database (no table '" + table + "')");
      for (const std::string& c : columns)
        if (!have.count(c))
          fail(ExitCode::kInputMalformed,
               name_ + ": not a COLMAP database of a known schema (table '" + table + "' has no column '" + c + "')");
      if (table == "two_view_geometries") has_pose_columns_ = have.count("qvec") && have.count("tvec");
    }
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

Database::~Database() { sqlite3_close(db_); }

std::map<std::int64_t, DbCamera> Database::read_cameras() {
  std::map<std::int64_t, DbCamera> cams;
  Statement s(db_, "SELECT camera_id, model, width, height, params, prior_focal_length FROM cameras", name_);
  while (s.step(name_) == SQLITE_ROW) {
    DbCamera c;
    c.id = sqlite3_column_int64(s.get(), 0);
    c.model = sqlite3_column_int(s.get(), 1);
    c.width = sqlite3_column_int(s.get(), 2);
    c.height = sqlite3_column_int(s.get(), 3);
    const int bytes = sqlite3_column_bytes(s.get(), 4);
    if (bytes % 8 != 0 || bytes > 8 * 64)
      fail(ExitCode::kInputMalformed, name_ + ": camera " + std::to_string(c.id) + ": params blob of " +
                                          std::to_string(bytes) + " bytes is not a list of float64");
    c.params.resize(bytes / 8);
    if (bytes) std::memcpy(c.params.data(), sqlite3_column_blob(s.get(), 4), bytes);
    c.prior_focal_length = sqlite3_column_int(s.get(), 5) != 0;
    cams[c.id] = c;
  }
  return cams;
}

std::map<std::int64_t, DbImage> Database::read_images() {
  std::map<std::int64_t, DbImage> images;
  {
    Statement s(db_, "SELECT image_id, name, camera_id FROM images", name_);
    while (s.step(name_) == SQLITE_ROW) {
      DbImage im;
      im.id = sqlite3_column_int64(s.get(), 0);
      const auto* name = reinterpret_cast<const char*>(sqlite3_column_text(s.get(), 1));
      im.name = name ? name : "";
      im.camera_id = sqlite3_column_int64(s.get(), 2);
      if (im.id < 0 || im.id >= kMaxImageId)
        fail(ExitCode::kInputMalformed, name_ + ": image id " + std::to_string(im.id) + " out of range");
      images[im.id] = im;
    }
  }
  Statement s(db_, "SELECT image_id, rows, cols, data FROM keypoints", name_);
  while (s.step(name_) == SQLITE_ROW) {
    const std::int64_t id = sqlite3_column_int64(s.get(), 0);
    const std::int64_t rows = sqlite3_column_int64(s.get(), 1), cols = sqlite3_column_int64(s.get(), 2);
    const std::int64_t bytes = sqlite3_column_bytes(s.get(), 3);
    const std::string where = name_ + ": keypoints of image " + std::to_string(id);
    auto it = images.find(id);
    if (it == images.end()) fail(ExitCode::kInputMalformed, where + ": no such image");
    if (rows < 0 || rows > (1 << 24) || (rows > 0 && cols != 2 && cols != 4 && cols != 6))
      fail(ExitCode::kInputMalformed, where + ": " + std::to_string(rows) + " x " + std::to_string(cols) +
                                          " is not a keypoint table (cols 2, 4 or 6)");
    if (bytes != rows * cols * 4)
      fail(ExitCode::kInputMalformed, where + ": blob of " + std::to_string(bytes) + " bytes for " +
                                          std::to_string(rows) + " x " + std::to_string(cols) + " float32");
    std::vector<float> all(static_cast<std::size_t>(rows * cols));
    if (bytes) std::memcpy(all.data(), sqlite3_column_blob(s.get(), 3), static_cast<std::size_t>(bytes));
    it->second.xy.resize(static_cast<std::size_t>(2 * rows));
    for (std::int64_t r = 0; r < rows; ++r) {
      const float x = all[r * cols], y = all[r * cols + 1];
      if (!std::isfinite(x) || !std::isfinite(y))
        fail(ExitCode::kInputMalformed, where + ": keypoint " + std::to_string(r) + " is not finite");
      it->second.xy[2 * r] = x;
      it->second.xy[2 * r + 1] = y;
    }
  }
  return images;
}

std::vector<DbMatches> Database::read_matches(const std::map<std::int64_t, DbImage>& images) {
  std::vector<DbMatches> out;
  Statement s(db_, "SELECT pair_id, rows, cols, data FROM matches ORDER BY pair_id", name_);
  while (s.step(name_) == SQLITE_ROW) {
    DbMatches m;
    m.pair_id = sqlite3_column_int64(s.get(), 0);
    image_ids_of(m.pair_id, m.image_id1, m.image_id2);
    const std::int64_t rows = sqlite3_column_int64(s.get(), 1), cols = sqlite3_column_int64(s.get(), 2);
    const std::int64_t bytes = sqlite3_column_bytes(s.get(), 3);
    const std::string where = name_ + ": matches of pair " + std::to_string(m.pair_id) + " (images " +
                              std::to_string(m.image_id1) + ", " + std::to_string(m.image_id2) + ")";
    const auto a = images.find(m.image_id1), b = images.find(m.image_id2);
    if (m.pair_id < 0 || a == images.end() || b == images.end() || m.image_id1 >= m.image_id2)
      fail(ExitCode::kInputMalformed, where + ": not a pair of two images of the database");
    if (rows < 0 || rows > (1 << 24) || (rows > 0 && cols != 2) || bytes != rows * cols * 4)
      fail(ExitCode::kInputMalformed, where + ": " + std::to_string(rows) + " x " + std::to_string(cols) +
                                          " uint32 in a blob of " + std::to_string(bytes) + " bytes");
    m.idx.resize(static_cast<std::size_t>(rows * 2));
    if (bytes) std::memcpy(m.idx.data(), sqlite3_column_blob(s.get(), 3), static_cast<std::size_t>(bytes));
    for (std::int64_t r = 0; r < rows; ++r)
      if (m.idx[2 * r] >= static_cast<std::uint32_t>(a->second.num_keypoints()) ||
          m.idx[2 * r + 1] >= static_cast<std::uint32_t>(b->second.num_keypoints()))
        fail(ExitCode::kInputMalformed, where + ": match " + std::to_string(r) + " names a keypoint that does not exist");
    out.push_back(std::move(m));
  }
  return out;
}

std::map<std::int64_t, TwoViewGeometry> Database::read_two_view_geometries() {
  std::map<std::int64_t, TwoViewGeometry> out;
  Statement s(db_, "SELECT pair_id, rows, cols, data, config, F, E, H FROM two_view_geometries", name_);
  while (s.step(name_) == SQLITE_ROW) {
    TwoViewGeometry g;
    const std::int64_t id = sqlite3_column_int64(s.get(), 0);
    const std::int64_t rows = sqlite3_column_int64(s.get(), 1);
    const std::int64_t bytes = sqlite3_column_bytes(s.get(), 3);
    if (rows < 0 || bytes != rows * 8)
      fail(ExitCode::kInputMalformed, name_ + ": two_view_geometries of pair " + std::to_string(id) + ": bad blob");
    g.inliers.resize(static_cast<std::size_t>(rows * 2));
    if (bytes) std::memcpy(g.inliers.data(), sqlite3_column_blob(s.get(), 3), static_cast<std::size_t>(bytes));
    g.config = sqlite3_column_int(s.get(), 4);
    Eigen::Matrix3d* mats[3] = {&g.F, &g.E, &g.H};
    for (int k = 0; k < 3; ++k) {
      if (sqlite3_column_bytes(s.get(), 5 + k) != 72) continue;
      const auto* v = static_cast<const double*>(sqlite3_column_blob(s.get(), 5 + k));
      for (int e = 0; e < 9; ++e) (*mats[k])(e / 3, e % 3) = v[e];
    }
    out[id] = g;
  }
  return out;
}

void Database::write_two_view_geometries(const std::vector<std::pair<std::int64_t, TwoViewGeometry>>& rows,
                                         const RowObserver& before_row) {
  if (sqlite3_exec(db_, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr) != SQLITE_OK)
    fail(ExitCode::kOutputUnwritable, name_ + ": cannot start a write transaction: " + sqlite_message(db_));
  try {
    const std::string sql =
        has_pose_columns_
            ? "INSERT OR REPLACE INTO two_view_geometries(pair_id, rows, cols, data, config, F, E, H, qvec, tvec) "
              "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"
            : "INSERT OR REPLACE INTO two_view_geometries(pair_id, rows, cols, data, config, F, E, H) "
              "VALUES(?, ?, ?, ?, ?, ?, ?, ?)";
    Statement s(db_, sql, name_);
    std::size_t written = 0;
    for (const auto& [pair_id, g] : rows) {
      if (before_row) before_row(written);
      ++written;
      sqlite3_stmt* st = s.get();
      sqlite3_reset(st);
      sqlite3_clear_bindings(st);
      const bool empty = g.inliers.empty();
      sqlite3_bind_int64(st, 1, pair_id);
      sqlite3_bind_int64(st, 2, static_cast<std::int64_t>(g.inliers.size() / 2));
      sqlite3_bind_int64(st, 3, 2);
      bind_blob(st, 4, g.inliers.data(), g.inliers.size() * sizeof(std::uint32_t));
      sqlite3_bind_int64(st, 5, g.config);
      bind_matrix(st, 6, g.F, empty);
      bind_matrix(st, 7, g.E, empty);
      bind_matrix(st, 8, g.H, empty);
      if (has_pose_columns_) {
        bind_blob(st, 9, g.qvec.data(), empty ? 0 : 4 * sizeof(double));
        bind_blob(st, 10, g.tvec.data(), empty ? 0 : 3 * sizeof(double));
      }
      if (sqlite3_step(st) != SQLITE_DONE)
        fail(ExitCode::kOutputUnwritable, name_ + ": writing two_view_geometries: " + sqlite_message(db_));
    }
    if (sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK)
      fail(ExitCode::kOutputUnwritable, name_ + ": commit failed: " + sqlite_message(db_));
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

}  // namespace lmhls::colmap
