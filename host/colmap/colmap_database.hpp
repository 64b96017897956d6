// COLMAP's SQLite database (the schema COLMAP 3.8 creates; qvec/tvec optional): the tables `lmhls colmap verify`
// reads (cameras, images, keypoints, matches) and the one it writes (two_view_geometries).
//
// Conventions (COLMAP src/base/database.cc, 3.8):
//   pair_id = image_id1 * 2147483647 + image_id2 with image_id1 < image_id2; the match blobs of a pair list
//   (keypoint index in image_id1, keypoint index in image_id2) as uint32 pairs (rows x 2).
//   keypoints: rows x cols float32, cols 2 (x, y), 4 (x, y, scale, orientation) or 6 (x, y, affine a11 a12
//   a21 a22); pixel coordinates with the centre of the top-left pixel at (0.5, 0.5).
//   two_view_geometries: inlier matches as above, config (ConfigurationType), F, E, H as 9 float64 row-major,
//   qvec (4 float64, w x y z) and tvec (3 float64) of the relative pose; an empty geometry (fewer inliers
//   than the minimum) has config 0, rows 0 and NULL blobs.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

struct sqlite3;

namespace lmhls::colmap {

// TwoViewGeometry::ConfigurationType of COLMAP.
enum Config : int {
  kUndefined = 0,
  kDegenerate = 1,
  kCalibrated = 2,
  kUncalibrated = 3,
  kPlanar = 4,
  kPanoramic = 5,
  kPlanarOrPanoramic = 6,
  kWatermark = 7,
  kMultiple = 8,
};
const char* config_name(int config);

constexpr std::int64_t kMaxImageId = 2147483647;
std::int64_t pair_id_of(std::int64_t image_id1, std::int64_t image_id2);  // orders the ids
void image_ids_of(std::int64_t pair_id, std::int64_t& image_id1, std::int64_t& image_id2);

struct DbCamera {
  std::int64_t id = 0;
  int model = -1;  // COLMAP model id: 0 SIMPLE_PINHOLE, 1 PINHOLE, 2 SIMPLE_RADIAL, 3 RADIAL, 4 OPENCV, ...
  int width = 0, height = 0;
  std::vector<double> params;
  bool prior_focal_length = false;
};

struct DbImage {
  std::int64_t id = 0, camera_id = 0;
  std::string name;
  std::vector<float> xy;  // keypoint positions, x y per keypoint
  int num_keypoints() const { return static_cast<int>(xy.size() / 2); }
};

struct DbMatches {
  std::int64_t pair_id = 0, image_id1 = 0, image_id2 = 0;  // image_id1 < image_id2
  std::vector<std::uint32_t> idx;                           // 2 per match: keypoint in image 1, in image 2
  int size() const { return static_cast<int>(idx.size() / 2); }
};

struct TwoViewGeometry {
  int config = kUndefined;
  std::vector<std::uint32_t> inliers;  // 2 per inlier match, as DbMatches::idx
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero(), E = Eigen::Matrix3d::Zero(), H = Eigen::Matrix3d::Zero();
  Eigen::Vector4d qvec = Eigen::Vector4d::Zero();
  Eigen::Vector3d tvec = Eigen::Vector3d::Zero();
};

// An open COLMAP database. Opening checks that the file exists, is an intact SQLite database (quick_check)
// and has COLMAP's tables and columns; otherwise UserError (kInputMissing / kInputMalformed) with a one-line
// message naming the file. Nothing is written until write_two_view_geometries.
class Database {
 public:
  explicit Database(const std::string& path);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  std::map<std::int64_t, DbCamera> read_cameras();
  // Images with their keypoints (validated: blob size, finite coordinates).
  std::map<std::int64_t, DbImage> read_images();
  // The raw matches of every pair (validated against the images' keypoint counts).
  std::vector<DbMatches> read_matches(const std::map<std::int64_t, DbImage>& images);
  std::map<std::int64_t, TwoViewGeometry> read_two_view_geometries();
  // Inserts or replaces the rows of these pairs, all in one transaction: on any failure the transaction is
  // rolled back and the database is as it was (a killed process leaves an uncommitted journal that SQLite
  // rolls back on the next open). `before_row(k)`, when given, runs before row k is written, inside the
  // transaction: the rollback tests fail or kill the process there (testbench/colmap/lmhls_with_faults.cpp).
  using RowObserver = std::function<void(std::size_t rows_written)>;
  void write_two_view_geometries(const std::vector<std::pair<std::int64_t, TwoViewGeometry>>& rows,
                                 const RowObserver& before_row = nullptr);
  bool has_pose_columns() const { return has_pose_columns_; }

 private:
  std::string name_;  // the path, printable(), as messages quote it
  sqlite3* db_ = nullptr;
  bool has_pose_columns_ = false;
  [[noreturn]] void fail_sql(const std::string& what) const;
};

}  // namespace lmhls::colmap
