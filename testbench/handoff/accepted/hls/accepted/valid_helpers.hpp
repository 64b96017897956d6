// Helper of valid_patterns.hpp: a quoted include of another hls/ header, = delete, a kName constant.
#pragma once

namespace accepted {

constexpr int kHelperWords = 9;

struct NoCopy {
  NoCopy() = default;
  NoCopy(const NoCopy&) = delete;
  NoCopy& operator=(const NoCopy&) = delete;
  int f_new[kHelperWords];  // 'new' inside an identifier is not an allocation
};

}  // namespace accepted
