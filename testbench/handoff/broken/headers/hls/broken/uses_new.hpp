// Broken on purpose: heap allocation inside a kernel.
#pragma once
inline int* broken_buffer(int n) { return new int[n > 0 ? n : 1]; }
