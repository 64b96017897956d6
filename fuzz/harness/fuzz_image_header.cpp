// The checks `lmhls refine IMG1 IMG2` makes on an image file before decoding it, through the same calls
// as load_grayscale (read_image_bytes, then check_image_bytes): size and emptiness, the PNG/JPEG header's
// pixel count, and the container walk that refuses truncated or corrupt PNG and JPEG files.
// Properties: no crash, no read out of bounds, and a refusal is a UserError of class 4 whose message is one
// printable line naming the file. (Decoding itself is OpenCV's and is not fuzzed here.)
#include <vector>

#include "fuzz/harness/fuzz_common.hpp"
#include "host/image/image_io.hpp"

using namespace lmhls;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static fuzz::MemFile file;
  const std::string& path = file.set(data, size);
  try {
    const std::vector<unsigned char> bytes = image::read_image_bytes(path);
    FUZZ_CHECK(bytes.size() == size && std::equal(bytes.begin(), bytes.end(), data), "read back different bytes");
    image::check_image_bytes(bytes, path);
  } catch (const UserError& e) {
    fuzz::check_message(e, path, {ExitCode::kInputMalformed});
  }
  return 0;
}
