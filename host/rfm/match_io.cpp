// Text formats of the refine command: match files (x1 y1 x2 y2 per line) and 3x3 matrices (9 numbers).
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "host/common/errors.hpp"
#include "host/common/input_file.hpp"
#include "host/rfm/refine.hpp"

namespace lmhls {
namespace {

std::ifstream open_input(const std::string& path, const char* what) {
  check_input_path(path, what);
  std::ifstream in(path);
  if (!in) fail(ExitCode::kInputMissing, printable(path, 400) + ": cannot open " + what);
  return in;
}

// Parses one number token strictly (the whole token must be a number; "nan" and "inf" parse and are
// then rejected as non-finite by the caller).
bool parse_number(const std::string& token, double& value) {
  const char* begin = token.c_str();
  char* end = nullptr;
  errno = 0;
  value = std::strtod(begin, &end);
  return end != begin && end == begin + token.size() && errno != ERANGE;  // an embedded NUL is not a number
}

std::string strip_comment(const std::string& line) {
  const std::size_t hash = line.find('#');
  return hash == std::string::npos ? line : line.substr(0, hash);
}

// The finite numbers of one line (comments stripped); a token that is not one fails naming path:line.
std::vector<double> line_numbers(const std::string& path, long number, const std::string& line) {
  const std::string where = printable(path, 400) + ":" + std::to_string(number);
  std::istringstream fields(strip_comment(line));
  std::string token;
  std::vector<double> values;
  while (fields >> token) {
    double v;
    if (!parse_number(token, v))
      fail(ExitCode::kInputMalformed, where + ": '" + printable(token) + "' is not a number");
    if (!std::isfinite(v))
      fail(ExitCode::kInputMalformed, where + ": non-finite value '" + printable(token) + "'");
    values.push_back(v);
  }
  return values;
}

}  // namespace

std::vector<Match> read_matches_file(const std::string& path) {
  std::ifstream in = open_input(path, "match file");
  std::vector<Match> matches;
  std::string line;
  for (long number = 1; std::getline(in, line); ++number) {
    const std::vector<double> values = line_numbers(path, number, line);
    if (values.empty()) continue;
    if (values.size() != 4)
      fail(ExitCode::kInputMalformed, printable(path, 400) + ":" + std::to_string(number) + ": expected 4 numbers 'x1 y1 x2 y2', got " +
                                          std::to_string(values.size()));
    matches.push_back({values[0], values[1], values[2], values[3]});
  }
  if (in.bad()) fail(ExitCode::kInputMalformed, printable(path, 400) + ": read error");
  return matches;
}

Eigen::Matrix3d read_matrix_file(const std::string& path) {
  std::ifstream in = open_input(path, "matrix file");
  const std::string name = printable(path, 400);
  std::vector<double> values;
  std::string line;
  for (long number = 1; std::getline(in, line); ++number) {
    for (double v : line_numbers(path, number, line)) values.push_back(v);
    if (values.size() > 9) fail(ExitCode::kInputMalformed, name + ": more than 9 numbers (expected a 3x3 matrix)");
  }
  if (values.size() != 9)
    fail(ExitCode::kInputMalformed, name + ": expected 9 numbers (a 3x3 matrix, row-major), got " +
                                        std::to_string(values.size()));
  Eigen::Matrix3d F;
  F << values[0], values[1], values[2], values[3], values[4], values[5], values[6], values[7], values[8];
  if (!(F.norm() > 0)) fail(ExitCode::kInputMalformed, name + ": the matrix is zero");
  return F;
}

}  // namespace lmhls
