// Broken on purpose: an unused variable is a -Wall warning, an error under -Werror.
#pragma once
inline int broken_unused(int n) {
  int unused = n * 2;
  return n;
}
