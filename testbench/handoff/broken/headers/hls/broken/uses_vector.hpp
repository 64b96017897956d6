// Broken on purpose: <vector> is not one of the standard headers allowed in hls/ (and it allocates).
#pragma once
#include <vector>
inline int broken_count(int n) { return n; }
