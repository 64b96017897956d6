// Stage 4 (seed Table 2, Table 3, Fig. 3-4): forward-difference Jacobian, pipelined over parameters.
//
// Column k of J is (F(x + delta_k e_k) - f) / delta_k with delta_k = eps_fd * |x_k| (seed Table 3), and
// delta_k = eps_fd when |x_k| < eps_fd (the safeguard: a zero parameter would otherwise give delta = 0).
// eps_fd defaults to sqrt(machine epsilon) of T, which balances truncation error (~delta) against
// rounding error (~eps / delta) of the difference.
//
// Pipelining (seed Fig. 4): step s evaluates the objective for parameter s into one half of a ping-pong
// buffer while the difference for parameter s-1 is taken from the other half, so the function unit never
// waits for the divider. The two halves are independent, which the DEPENDENCE pragma tells the tool.
//
// J is stored by parameter: J[k][i] = d f_i / d x_k, the layout stage 5's inner products stream.
#pragma once

#include "hls/common/hls_math.hpp"

namespace lmhls {

template <class T>
inline T default_fd_step() {
  return hls_sqrt(T(NumericTraits<T>::kEps));
}

template <class T>
inline T fd_delta(const T& xk, const T& eps_fd) {
  const T magnitude = hls_abs(xk);
  return magnitude < eps_fd ? eps_fd : T(eps_fd * magnitude);
}

template <class Obj, class T = typename Obj::Scalar>
inline void stage4_jacobian(Obj& obj, const typename Obj::State& x, const T f[Obj::kMaxResiduals],
                            T J[Obj::kParams][Obj::kMaxResiduals], const T& eps_fd) {
  constexpr int P = Obj::kParams;
  constexpr int M = Obj::kMaxResiduals;
  const int n = obj.residual_count();
  T wa[2][M];
#pragma HLS ARRAY_PARTITION variable=wa complete dim=1
#pragma HLS DEPENDENCE variable=wa inter false
  T delta[2];
JacobianSteps:
  for (int step = 0; step <= P; ++step) {
    if (step < P) {
      const int half = step & 1;
      delta[half] = fd_delta(obj.parameter(x, step), eps_fd);
      typename Obj::State shifted;
      obj.perturb(x, step, delta[half], shifted);
      obj.residuals(shifted, wa[half]);
    }
    if (step > 0) {
      const int k = step - 1;
      const int half = k & 1;
      const T inv_delta = T(1) / delta[half];
    JacobianDifference:
      for (int i = 0; i < n; ++i) {
#pragma HLS LOOP_TRIPCOUNT min=8 max=M
#pragma HLS PIPELINE II=1
        J[k][i] = (wa[half][i] - f[i]) * inv_delta;
      }
    }
  }
}

}  // namespace lmhls
