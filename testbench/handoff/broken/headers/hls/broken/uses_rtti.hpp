// Broken on purpose: typeid needs RTTI, rejected by -fno-rtti.
#pragma once
#include <cstdint>
struct BrokenBase { int v; };
inline bool broken_same(const BrokenBase& a, const BrokenBase& b) { return typeid(a) == typeid(b); }
