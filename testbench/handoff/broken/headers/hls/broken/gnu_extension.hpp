// Broken on purpose: a GNU statement expression, not ISO C++ (-Wpedantic -Werror); a vendor front end
// need not accept it.
#pragma once
inline int broken_clamp(int x) { return ({ int y = x < 0 ? 0 : x; y; }); }
