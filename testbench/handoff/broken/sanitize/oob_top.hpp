// Broken fixture: see oob_top.cpp.
#pragma once
constexpr int kBrokenOobMax = 64;
extern "C" float broken_oob_top(const float v[kBrokenOobMax], int n);
