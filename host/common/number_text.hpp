// Numbers as the host's messages and reports print them: one printf conversion of one double.
#pragma once

#include <string>

namespace lmhls {

// `value` formatted by `printf_format`, a format holding exactly one double conversion ("%.3f", "%g");
// the result is cut at 63 characters (no conversion of one double is longer).
std::string format_number(const char* printf_format, double value);

// The shortest general form ("%g"): what a message echoes back of a number the user gave.
inline std::string short_number(double value) { return format_number("%g", value); }

}  // namespace lmhls
