// Match files (`refine --matches`) and F files (`refine --init`): read_matches_file and read_matrix_file on
// arbitrary bytes, opened by path as the CLI opens them.
// Properties: either a result whose every value is finite (a matrix also non-zero), or a UserError of
// class 4 (malformed) whose message is one printable line naming the file.
#include <cmath>

#include "fuzz/harness/fuzz_common.hpp"
#include "host/rfm/refine.hpp"

using namespace lmhls;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static fuzz::MemFile file;
  const std::string& path = file.set(data, size);
  try {
    for (const Match& m : read_matches_file(path))
      FUZZ_CHECK(std::isfinite(m.x1) && std::isfinite(m.y1) && std::isfinite(m.x2) && std::isfinite(m.y2),
                 "non-finite match accepted");
  } catch (const UserError& e) {
    fuzz::check_message(e, path, {ExitCode::kInputMalformed});
  }
  try {
    const Eigen::Matrix3d F = read_matrix_file(path);
    FUZZ_CHECK(F.allFinite() && F.norm() > 0, "non-finite or zero matrix accepted");
  } catch (const UserError& e) {
    fuzz::check_message(e, path, {ExitCode::kInputMalformed});
  }
  return 0;
}
