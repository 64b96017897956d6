// The pairs list of `lmhls refine --pairs LIST` (one `IMG1 IMG2` per line): run_batch on arbitrary list
// text, one job, as the CLI calls it. The list lives in an empty private folder, so relative names resolve
// to files that do not exist; every listed pair then fails at loading and the batch must go on.
// Properties: the batch returns 0 or 8, or refuses the list itself with a class 3/4 UserError naming it;
// every output line is valid JSON, in list order (pair = 0, 1, 2, ...), and a failed pair carries a
// one-line error and an exit code. Inputs naming /dev, /proc or /sys are skipped: a list may name a
// device, which the CLI would open like any file (reading it is bounded, see read_image_bytes), but a
// harness must not read the fuzzing process's own terminal or descriptors.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz/harness/fuzz_common.hpp"
#include "host/image/batch.hpp"

using namespace lmhls;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzz::TempFolder folder("lmhls_fuzz_pairs");
  static const std::string list = folder.path + "/pairs.txt";
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const char* device : {"/dev", "/proc", "/sys"})
    if (text.find(device) != std::string::npos) return 0;
  std::ofstream(list, std::ios::binary | std::ios::trunc) << text;
  std::ostringstream out, progress;
  try {
    const int code = image::run_batch(list, 1, image::PairOptions{}, out, progress);
    FUZZ_CHECK(code == 0 || code == static_cast<int>(ExitCode::kPartialBatch), "batch exit code %d", code);
    std::istringstream lines(out.str());
    std::size_t index = 0;
    for (std::string line; std::getline(lines, line); ++index) {
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(line);
      } catch (const std::exception& e) {
        FUZZ_CHECK(false, "output line %zu is not JSON (%s): %s", index, e.what(), line.c_str());
      }
      FUZZ_CHECK(j.value("pair", std::size_t(-1)) == index, "line %zu out of order: %s", index, line.c_str());
      if (j.contains("error")) {
        const std::string err = j["error"].get<std::string>();
        for (unsigned char c : err) FUZZ_CHECK(c >= 0x20 && c != 0x7F, "control byte in error: %s", err.c_str());
        FUZZ_CHECK(j["exit_code"].get<int>() >= 1 && j["exit_code"].get<int>() <= 10, "exit code %s", line.c_str());
      }
    }
    FUZZ_CHECK(index > 0, "a listed batch printed nothing");
  } catch (const UserError& e) {
    fuzz::check_message(e, list, {ExitCode::kInputMissing, ExitCode::kInputMalformed});
  }
  return 0;
}
