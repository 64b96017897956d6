// Broken on purpose: a variable-length array has no fixed size for synthesis (-Wvla -Werror).
#pragma once
inline int broken_vla(int n) {
  int buf[n];
  buf[0] = n;
  return buf[0];
}
