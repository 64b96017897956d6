#include "host/ba/free_parameters.hpp"

#include <map>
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

FreeBlocks free_blocks(const FreeParameters& f, int cameras) {
  std::vector<std::vector<int>> images(f.count);  // the images copying each parameter, ascending
  for (int j = 0; j < cameras; ++j)
    for (int p = 0; p < 9; ++p)
      if (f.index[9 * j + p] >= 0) images[f.index[9 * j + p]].push_back(j);
  FreeBlocks b;
  b.slot.assign(f.count, -1);
  std::map<std::vector<int>, int> block_of;  // a group's images -> its block
  std::vector<int> filled;                   // parameters placed in each block
  for (int q = 0; q < f.count; ++q) {
    const auto it = block_of.try_emplace(images[q], b.blocks).first;
    if (it->second == b.blocks) {
      ++b.blocks;
      filled.push_back(0);
    }
    b.slot[q] = 9 * it->second + filled[it->second]++;
  }
  b.used.assign(9 * static_cast<std::size_t>(b.blocks), 0);
  b.shared.assign(b.blocks, 0);
  for (int q = 0; q < f.count; ++q) {
    b.used[b.slot[q]] = 1;
    if (images[q].size() > 1) b.shared[b.slot[q] / 9] = 1;
  }
  return b;
}

}  // namespace lmhls::ba
