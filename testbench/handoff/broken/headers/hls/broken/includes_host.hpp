// Broken on purpose: a kernel header including host code (Eigen, STL and all that comes with it).
#pragma once
#include "host/rfm/refine.hpp"
