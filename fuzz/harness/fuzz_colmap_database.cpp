// COLMAP databases (`lmhls colmap verify --database DB`): the bytes are the database file; it is opened as
// verify opens it (colmap::Database) and read as verify reads it (cameras, images with keypoints, matches
// checked against the keypoint counts), plus the two-view geometries the same class reads.
// The verification itself (RANSAC and the RFM kernel per pair) is fuzzed by rfm_kernel, not here.
//
// Properties:
//  - a refusal is a UserError naming the file, one printable line: class 3 or 4 when opening, class 4 when
//    reading;
//  - what is read is consistent: map keys equal the ids, image ids in [0, 2^31 - 1), keypoints finite, every
//    matched pair names two existing images with image_id1 < image_id2 and pair_id = pair_id_of(...), every
//    match index below its image's keypoint count, blobs of whole rows;
//  - reading never writes (the header: nothing is written until write_two_view_geometries): the file's bytes
//    are unchanged afterwards and no journal, WAL or shared-memory file is left beside it;
//  - no allocation beyond -malloc_limit_mb (scripts/fuzz.sh) from a row count or blob size that lies.
#include <sys/stat.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "fuzz/harness/fuzz_common.hpp"
#include "host/colmap/colmap_database.hpp"

using namespace lmhls;
using namespace lmhls::colmap;

namespace {
bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

void read_all(Database& db) {
  for (const auto& [id, c] : db.read_cameras()) {
    FUZZ_CHECK(c.id == id, "camera key %lld holds camera %lld", (long long)id, (long long)c.id);
    FUZZ_CHECK(c.params.size() <= 64, "camera %lld: %zu parameters", (long long)id, c.params.size());
  }
  const std::map<std::int64_t, DbImage> images = db.read_images();
  for (const auto& [id, im] : images) {
    FUZZ_CHECK(im.id == id && id >= 0 && id < kMaxImageId, "image key %lld holds image %lld", (long long)id, (long long)im.id);
    FUZZ_CHECK(im.xy.size() % 2 == 0, "image %lld: odd keypoint coordinate count", (long long)id);
    for (float v : im.xy) FUZZ_CHECK(std::isfinite(v), "image %lld: non-finite keypoint accepted", (long long)id);
  }
  for (const DbMatches& m : db.read_matches(images)) {
    const auto a = images.find(m.image_id1), b = images.find(m.image_id2);
    FUZZ_CHECK(a != images.end() && b != images.end() && m.image_id1 < m.image_id2 &&
                   m.pair_id == pair_id_of(m.image_id1, m.image_id2),
               "matches of pair %lld: not a pair of existing images", (long long)m.pair_id);
    FUZZ_CHECK(m.idx.size() % 2 == 0, "matches of pair %lld: odd index count", (long long)m.pair_id);
    for (std::size_t k = 0; k < m.idx.size(); k += 2)
      FUZZ_CHECK(m.idx[k] < std::uint32_t(a->second.num_keypoints()) &&
                     m.idx[k + 1] < std::uint32_t(b->second.num_keypoints()),
                 "matches of pair %lld: index beyond the keypoints accepted", (long long)m.pair_id);
  }
  for (const auto& [id, g] : db.read_two_view_geometries())
    FUZZ_CHECK(g.inliers.size() % 2 == 0, "geometry of pair %lld: odd inlier index count", (long long)id);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzz::TempFolder folder("lmhls_fuzz_colmap_database");
  static const std::string path = folder.path + "/database.db";
  static const std::string side[3] = {path + "-journal", path + "-wal", path + "-shm"};
  fuzz::write_file(path, data, size);
  try {
    Database db(path);
    try {
      read_all(db);
    } catch (const UserError& e) {
      fuzz::check_message(e, path, {ExitCode::kInputMalformed});
    }
  } catch (const UserError& e) {
    fuzz::check_message(e, path, {ExitCode::kInputMissing, ExitCode::kInputMalformed});
  }
  // Closed now (the destructor ran in either branch): the file as it was, nothing beside it.
  std::ifstream in(path, std::ios::binary);
  const std::string after((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  FUZZ_CHECK(after.size() == size && std::memcmp(after.data(), data, size) == 0, "reading changed the database file");
  for (const std::string& s : side) {
    FUZZ_CHECK(!exists(s), "%s left beside the database", s.c_str());
  }
  return 0;
}
