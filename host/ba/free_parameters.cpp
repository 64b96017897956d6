#include "host/ba/free_parameters.hpp"

#include <set>

namespace lmhls::ba {

std::string free_parameters_violation(const FreeParameters& f, int cameras) {
  if (f.identity()) return "";
  if (static_cast<long long>(f.index.size()) != 9LL * cameras)
    return std::to_string(f.index.size()) + " parameter entries for " + std::to_string(cameras) +
           " cameras (9 per camera expected)";
  std::vector<char> used(f.count > 0 ? f.count : 0, 0);
  for (int j = 0; j < cameras; ++j) {
    std::set<int> own;
    for (int p = 0; p < 9; ++p) {
      const int q = f.index[9 * j + p];
      if (q == -1) continue;
      if (q < 0 || q >= f.count)
        return "camera " + std::to_string(j) + " parameter " + std::to_string(p) + " maps to " + std::to_string(q) +
               ", outside [0, " + std::to_string(f.count) + ")";
      if (!own.insert(q).second)
        return "camera " + std::to_string(j) + " copies free parameter " + std::to_string(q) + " twice";
      used[q] = 1;
    }
  }
  for (int q = 0; q < f.count; ++q)
    if (!used[q]) return "free parameter " + std::to_string(q) + " is copied by no camera";
  return "";
}

}  // namespace lmhls::ba
