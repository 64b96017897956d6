#include "host/common/terminal_text.hpp"

#include <cstdio>

namespace lmhls {
namespace {

// Length (2..4) and code point of the valid UTF-8 sequence starting at s[i], or length 0 when there is
// none (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF).
std::size_t utf8_sequence(std::string_view s, std::size_t i, char32_t& code_point) {
  const auto at = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b = at(i);
  std::size_t n = 0;
  unsigned lo = 0x80, hi = 0xBF;  // range of the second byte
  if (b >= 0xC2 && b <= 0xDF) n = 2;
  else if (b >= 0xE0 && b <= 0xEF) { n = 3; if (b == 0xE0) lo = 0xA0; if (b == 0xED) hi = 0x9F; }
  else if (b >= 0xF0 && b <= 0xF4) { n = 4; if (b == 0xF0) lo = 0x90; if (b == 0xF4) hi = 0x8F; }
  else return 0;
  if (i + n > s.size()) return 0;
  if (at(i + 1) < lo || at(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (at(i + k) < 0x80 || at(i + k) > 0xBF) return 0;
  code_point = b & (0xFF >> (n + 1));
  for (std::size_t k = 1; k < n; ++k) code_point = (code_point << 6) | (at(i + k) & 0x3F);
  return n;
}

// The non-ASCII code points a terminal acts on (the header lists them and why).
bool unsafe_code_point(char32_t c) {
  return (c >= 0x80 && c <= 0x9F) || (c >= 0x202A && c <= 0x202E) || (c >= 0x2066 && c <= 0x2069) ||
         c == 0x200E || c == 0x200F || c == 0x061C || c == 0x2028 || c == 0x2029;
}

bool safe_ascii(unsigned char b) { return b >= 0x20 && b != 0x7F; }

// printable() and terminal_line(): the one escaping rule, with or without the doubled backslash.
std::string escape(std::string_view text, std::size_t max_chars, bool double_backslash) {
  std::string out;
  char hex[8];
  for (std::size_t i = 0; i < text.size();) {
    if (out.size() >= max_chars) {
      out += "...";
      break;
    }
    const unsigned char b = static_cast<unsigned char>(text[i]);
    if (b < 0x80 && safe_ascii(b)) {
      if (b == '\\' && double_backslash) out += '\\';
      out += static_cast<char>(b);
      ++i;
      continue;
    }
    if (b >= 0x80) {
      char32_t c = 0;
      if (const std::size_t n = utf8_sequence(text, i, c)) {
        if (unsafe_code_point(c)) {
          std::snprintf(hex, sizeof hex, "\\u%04X", static_cast<unsigned>(c));
          out += hex;
        } else {
          out.append(text.substr(i, n));
        }
        i += n;
        continue;
      }
    }
    if (b == '\n') out += "\\n";
    else if (b == '\t') out += "\\t";
    else if (b == '\r') out += "\\r";
    else {
      std::snprintf(hex, sizeof hex, "\\x%02X", b);
      out += hex;
    }
    ++i;
  }
  return out;
}

}  // namespace

std::string printable(std::string_view text, std::size_t max_chars) { return escape(text, max_chars, true); }

std::string terminal_line(std::string_view message) { return escape(message, std::string_view::npos, false); }

bool terminal_safe(std::string_view line) {
  for (std::size_t i = 0; i < line.size();) {
    const unsigned char b = static_cast<unsigned char>(line[i]);
    if (b < 0x80) {
      if (!safe_ascii(b)) return false;
      ++i;
      continue;
    }
    char32_t c = 0;
    const std::size_t n = utf8_sequence(line, i, c);
    if (n == 0 || unsafe_code_point(c)) return false;
    i += n;
  }
  return true;
}

}  // namespace lmhls
