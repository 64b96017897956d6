// Broken on purpose: exceptions do not exist in hardware; -fno-exceptions rejects 'throw'.
#pragma once
inline int broken_checked(int n) {
  if (n < 0) throw 1;
  return n;
}
