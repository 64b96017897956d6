#include "host/ba/free_parameters.hpp"

#include <map>

namespace lmhls::ba {

std::string free_parameters_violation(const FreeParameters& f, int cameras) {
  if (f.identity()) return "";
  const int w = f.width;
  if (static_cast<long long>(f.index.size()) != static_cast<long long>(w) * cameras)
    return std::to_string(f.index.size()) + " parameter entries for " + std::to_string(cameras) + " cameras (" +
           std::to_string(w) + " per camera expected)";
  std::vector<char> used(f.count > 0 ? f.count : 0, 0);
  for (int j = 0; j < cameras; ++j) {
    for (int p = 0; p < w; ++p) {
      const int q = f.index[static_cast<std::size_t>(w) * j + p];
      if (q == -1) continue;
      if (q < 0 || q >= f.count)
        return "camera " + std::to_string(j) + " parameter " + std::to_string(p) + " maps to " + std::to_string(q) +
               ", outside [0, " + std::to_string(f.count) + ")";
      used[q] = 1;
    }
  }
  for (int q = 0; q < f.count; ++q)
    if (!used[q]) return "free parameter " + std::to_string(q) + " is copied by no camera";
  return "";
}

FreeBlocks free_blocks(const FreeParameters& f, int cameras) {
  const int w = f.width;
  std::vector<std::vector<int>> images(f.count);  // the images copying each parameter, ascending
  for (int j = 0; j < cameras; ++j)
    for (int p = 0; p < w; ++p) {
      const int q = f.index[static_cast<std::size_t>(w) * j + p];
      if (q >= 0 && (images[q].empty() || images[q].back() != j)) images[q].push_back(j);
    }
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
    b.slot[q] = w * it->second + filled[it->second]++;
  }
  b.used.assign(static_cast<std::size_t>(w) * b.blocks, 0);
  b.shared.assign(b.blocks, 0);
  for (int q = 0; q < f.count; ++q) {
    b.used[b.slot[q]] = 1;
    if (images[q].size() > 1) b.shared[b.slot[q] / w] = 1;
  }
  return b;
}

}  // namespace lmhls::ba
