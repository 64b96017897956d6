// Broken on purpose: virtual dispatch is not synthesizable.
#pragma once
struct BrokenShape {
  virtual int area() const { return 0; }
};
