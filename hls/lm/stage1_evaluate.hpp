// Stage 1 (seed Table 2): function evaluation, f = F(x) on the first iteration, f_new = F(x + h) after.
//
// The objective fills the residual vector; the stage turns it into the cost the rest of the core
// compares, cost = sum_i rho(f_i^2) (plain least squares: ||f||^2). A non-finite residual makes the cost
// non-finite, which stage 2 treats as a rejected step, so a bad trial point never reaches x.
#pragma once

#include "hls/common/hls_math.hpp"
#include "hls/common/robust_loss.hpp"

namespace lmhls {

template <class T, int MaxResiduals>
inline T robust_cost(const T f[MaxResiduals], int n, RobustLoss loss, const T& scale) {
  T total = T(0);
CostTerms:
  for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=8 max=MaxResiduals
#pragma HLS PIPELINE II=1
    total = total + robust_rho(loss, T(f[i] * f[i]), scale);
  }
  return total;
}

// x_eval is x (first iteration) or x_new = x (+) h (the objective's retraction, stage 1's "x + h").
template <class Obj, class T = typename Obj::Scalar>
inline T stage1_evaluate(Obj& obj, const typename Obj::State& x_eval, T f[Obj::kMaxResiduals],
                         RobustLoss loss, const T& scale) {
  obj.residuals(x_eval, f);
  return robust_cost<T, Obj::kMaxResiduals>(f, obj.residual_count(), loss, scale);
}

}  // namespace lmhls
