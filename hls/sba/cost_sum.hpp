// The number type of the bundle-adjustment cost 1/2 sum_o s_o (s_o = |eps_o|^2 or rho(|eps_o|^2)): double,
// also when the kernels run in float.
//
// Why. The LM keeps a step by its gain ratio (F(x) - F(x + delta)) / (the model's reduction), a difference
// of two sums of n positive terms. A sum accumulated in precision u over L lanes of n / L terms each is
// off by up to u (n / L) F. In float (u = 2^-24 = 6.0e-8) on the 3000-camera collection problem
// (n = 1.44e6 observations, L = 4, F = 2.44e5) that bound is 5e3, and the float sum of a run's result was
// in fact 12 below the double sum of the same float residuals (2.443305e5 against 2.443424e5), while the
// last of 10 steps lower F by 1 to 4: the gain ratio was noise there, and steps were kept or dropped on
// it. Summed in double, what is left is the error of the terms themselves. Each residual is a difference
// of two values of the image's scale |x| (hundreds of pixels), so it carries a few u |x| = 1e-4 px, and
// s_o carries 2 |eps_o| times that; n independent errors of that size add up to about sqrt(n) 2 |eps|
// 1e-4 = 0.1 px^2 on that problem (|eps| ~ 0.4 px), below the reductions the LM has to tell apart. After
// the change the float run's cost equals the double cost of its parameters to the 7 digits printed.
//
// What it costs in hardware: one double adder with its own lanes (as many as its latency, so one term per
// clock as before) and a float-to-double conversion in fabric, in place of the float adder of the cost; on
// the KC705 table 3 DSP48 instead of 2. The cost is one scalar per evaluation, so the port is unchanged.
#pragma once

namespace lmhls {
namespace sba {

using CostSum = double;

}  // namespace sba
}  // namespace lmhls
