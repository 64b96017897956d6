// Broken on purpose: RESOURCE was removed from Vitis HLS (BIND_OP / BIND_STORAGE replace it).
#pragma once
inline float broken_mul(float a, float b) {
  float p = a * b;
#pragma HLS RESOURCE variable=p core=FMul_fulldsp
  return p;
}
