// Instantiates the accepted patterns in both precisions under the strict hls/ flags (ctest
// handoff_accept_instantiate): valid code must compile warning-free, not only pass the source checkers.
#include "hls/accepted/valid_patterns.hpp"

template struct accepted::Patterns<float, 16, 4>;
template struct accepted::Patterns<double, 9, 5>;
