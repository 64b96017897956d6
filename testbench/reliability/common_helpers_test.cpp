// host/common/input_file and the test helpers this area adds: printable() escaping, input-path classes,
// the per-test temporary directory, and the byte-counting allocation counter.
#include <gtest/gtest.h>

#include <cstdint>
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

// The classes a terminal acts on (host/common/terminal_text.hpp), one test each; ordinary text stays.
TEST(Printable, C1ControlsEscaped) {
  // U+009B is CSI: "\u009B2J" would clear a terminal that honours C1 controls, "\u009B31m" turn it red.
  EXPECT_EQ(printable("\xc2\x9b" "2J\xc2\x9b" "31m 1 2 3"), "\\u009B2J\\u009B31m 1 2 3");
  EXPECT_EQ(printable("\xc2\x80\xc2\x96\xc2\x9f"), "\\u0080\\u0096\\u009F");
  EXPECT_EQ(printable("\xc2\xa0"), "\xc2\xa0");  // U+00A0, the first code point after C1, is text
}

TEST(Printable, BidirectionalFormattingEscaped) {
  // "Trojan Source": an override makes the terminal show the name reordered.
  EXPECT_EQ(printable("a\xe2\x80\xae" "b"), "a\\u202Eb");
  for (const char* s : {"\xe2\x80\xaa", "\xe2\x80\xab", "\xe2\x80\xac", "\xe2\x80\xad", "\xe2\x81\xa6",
                        "\xe2\x81\xa7", "\xe2\x81\xa8", "\xe2\x81\xa9", "\xe2\x80\x8e", "\xe2\x80\x8f", "\xd8\x9c"}) {
    const std::string e = printable(s);
    EXPECT_EQ(e.substr(0, 2), "\\u") << e;
    EXPECT_EQ(e.size(), 6u) << e;
  }
  EXPECT_EQ(printable("\xe2\x80\xa9\xe2\x80\xa8"), "\\u2029\\u2028");  // paragraph and line separators
}

TEST(Printable, LoneSurrogatesAndInvalidUtf8Escaped) {
  EXPECT_EQ(printable("\xed\xbf\xbf"), "\\xED\\xBF\\xBF");                 // U+DFFF, a low surrogate
  EXPECT_EQ(printable("\xf4\x90\x80\x80"), "\\xF4\\x90\\x80\\x80");     // above U+10FFFF
  EXPECT_EQ(printable("\xc2"), "\\xC2");                                   // C1's lead byte alone
}

TEST(Printable, OrdinaryNonAsciiTextShownAsIs) {
  const std::string japanese = "\xe5\x86\x99\xe7\x9c\x9f_\xe5\xb7\xa6.png";  // 写真_左.png
  EXPECT_EQ(printable(japanese), japanese);
  const std::string hebrew = "\xd7\xa9\xd7\x9c\xd7\x95\xd7\x9d";  // שלום: right-to-left text, no override
  EXPECT_EQ(printable(hebrew), hebrew);
  EXPECT_TRUE(terminal_safe(japanese));
}

TEST(TerminalText, GuardKeepsBackslashesAndSafeIsExact) {
  EXPECT_EQ(terminal_line("C:\\dir \xc2\x9b" "2J\n"), "C:\\dir \\u009B2J\\n");
  EXPECT_TRUE(terminal_safe("plain \\x1B text"));
  EXPECT_FALSE(terminal_safe("\x1b[31m"));
  EXPECT_FALSE(terminal_safe("\xc2\x9b"));
  EXPECT_FALSE(terminal_safe("\xe2\x81\xa6"));
  EXPECT_FALSE(terminal_safe("\xff"));
  EXPECT_FALSE(terminal_safe("two\nlines"));
  // Every message of the host passes the guard: a UserError built from raw text is safe.
  const UserError e(ExitCode::kInputMalformed, "raw \xc2\x9b" "2J \x1b[0m \xe2\x80\xae");
  EXPECT_TRUE(terminal_safe(e.what())) << e.what();
}

// Random byte strings: the result is always safe, and printable() of a safe string without backslashes is
// the string itself.
TEST(Printable, RandomBytesAlwaysSafe) {
  std::uint32_t state = 12345;
  for (int trial = 0; trial < 20000; ++trial) {
    std::string s(1 + trial % 13, '\0');
    for (char& c : s) {
      state = state * 1664525u + 1013904223u;
      const unsigned r = state >> 24;
      // Bias towards the lead bytes of the escaped classes (C2, E2, D8, ED, F4) and their continuations.
      static const unsigned char leads[] = {0xC2, 0xE2, 0x80, 0x81, 0x9B, 0xAE, 0xD8, 0xED, 0xF4};
      c = static_cast<char>(r < 128 ? leads[r % sizeof leads] : r);
    }
    const std::string e = printable(s, 10000);
    ASSERT_TRUE(terminal_safe(e)) << e;
    ASSERT_TRUE(terminal_safe(terminal_line(s)));
    if (terminal_safe(s) && s.find('\\') == std::string::npos) {
      ASSERT_EQ(e, s);
    }
  }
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
