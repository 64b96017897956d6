// Broken fixture: see heap_top.cpp.
#pragma once
constexpr int kBrokenHeapMax = 64;
extern "C" float broken_heap_top(const float v[kBrokenHeapMax], int n);
