// host/common/input_file and the test helpers this area adds: printable() escaping, input-path classes,
// the per-test temporary directory, and the byte-counting allocation counter.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "host/common/errors.hpp"
#include "host/common/input_file.hpp"
#include "testbench/common/alloc_counter.hpp"
#include "testbench/common/temp_dir.hpp"

namespace lmhls {
namespace {

TEST(Printable, EscapesControlBytesKeepsUtf8) {
  EXPECT_EQ(printable("plain 1.5e3"), "plain 1.5e3");
  EXPECT_EQ(printable(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(printable("\x1b[2J\x7f"), "\\x1B[2J\\x7F");
  EXPECT_EQ(printable("tab\there\nnl\r"), "tab\\there\\nnl\\r");
  EXPECT_EQ(printable("back\\slash"), "back\\\\slash");
  EXPECT_EQ(printable("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"), "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80");
  // Invalid UTF-8: a lone continuation byte, a truncated sequence, an overlong form, a surrogate.
  EXPECT_EQ(printable("\x80"), "\\x80");
  EXPECT_EQ(printable("\xe2\x82"), "\\xE2\\x82");
  EXPECT_EQ(printable("\xc0\xaf"), "\\xC0\\xAF");
  EXPECT_EQ(printable("\xed\xa0\x80"), "\\xED\\xA0\\x80");
  // Long input is cut.
  const std::string cut = printable(std::string(1000, '\x01'), 40);
  EXPECT_LE(cut.size(), 40u + 4 + 3);
  EXPECT_EQ(cut.substr(cut.size() - 3), "...");
}

TEST(Printable, EveryByteSequenceGivesSafeText) {
  std::string all;
  for (int b = 0; b < 256; ++b) all += char(b);
  const std::string s = printable(all, 10000);
  for (unsigned char c : s) EXPECT_TRUE(c >= 0x20 && c < 0x7F) << int(c);  // no valid UTF-8 in 0..255 singly
}

std::string input_error(const std::string& path) {
  try {
    check_input_path(path, "match file");
  } catch (const UserError& e) {
    EXPECT_EQ(e.code(), ExitCode::kInputMissing);
    return e.what();
  }
  return "";
}

TEST(InputPath, ClassesOfBadPath) {
  test::TempDir dir("input_path");
  EXPECT_EQ(input_error(dir / "absent"), dir / "absent" + ": cannot open match file: no such file");
  EXPECT_EQ(input_error(dir / "absent/below"), dir / "absent/below" + ": cannot open match file: no such file");
  EXPECT_EQ(input_error(dir.str()), dir.str() + ": is a directory (expected the match file)");
  std::ofstream(dir / "ok") << "1 2 3 4\n";
  EXPECT_EQ(input_error(dir / "ok"), "");
  EXPECT_EQ(read_input_file(dir / "ok", "match file"), "1 2 3 4\n");
  EXPECT_NE(input_error(dir / "bad\x1b" "name").find("bad\\x1Bname"), std::string::npos);
}

TEST(TempDir, RemovedWithItsContent) {
  std::filesystem::path kept;
  {
    test::TempDir a("tempdir"), b("tempdir");
    EXPECT_NE(a.path(), b.path());
    kept = a.path();
    std::filesystem::create_directories(a.path() / "sub/deeper");
    std::ofstream(a / "sub/deeper/file") << "x";
    EXPECT_TRUE(std::filesystem::exists(a / "sub/deeper/file"));
  }
  EXPECT_FALSE(std::filesystem::exists(kept));
}

// The counter counts bytes as well as calls, in the normal build (replaced operator new / malloc) and
// under ASan (the allocator hook): both are checked here with allocations the optimiser cannot drop.
TEST(AllocCounter, CountsCallsAndBytes) {
  test::AllocationScope scope;
  std::vector<char>* v = new std::vector<char>(1 << 20, 1);
  void* p = std::malloc(12345);
  static_cast<volatile char*>(p)[0] = 1;
  const std::size_t calls = scope.count(), bytes = scope.bytes();
  std::free(p);
  EXPECT_EQ((*v)[100], 1);
  delete v;
  EXPECT_GE(calls, 3u);
  EXPECT_GE(bytes, (1u << 20) + 12345u);
  EXPECT_LT(bytes, (1u << 20) + 12345u + 4096u);
}

}  // namespace
}  // namespace lmhls
