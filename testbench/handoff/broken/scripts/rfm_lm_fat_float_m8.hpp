// Broken fixture (see rfm_lm_fat_float_m8.cpp).
#pragma once
constexpr int kMaxMatches = 8;
extern "C" int rfm_lm_fat_float_m8(const float matches[kMaxMatches * 4], float f_out[9], int n, float scale);
