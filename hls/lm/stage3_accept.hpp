// Stage 3 (seed Table 2): on rho > 0 the trial point becomes the current one: x = x_new, f = f_new.
#pragma once

namespace lmhls {

template <class Obj, class T = typename Obj::Scalar>
inline void stage3_accept(const Obj& obj, typename Obj::State& x, T f[Obj::kMaxResiduals], T& cost,
                          const typename Obj::State& x_new, const T f_new[Obj::kMaxResiduals],
                          const T& cost_new) {
  x = x_new;
AcceptResiduals:
  for (int i = 0; i < obj.residual_count(); ++i) {
#pragma HLS LOOP_TRIPCOUNT min=8 max=Obj::kMaxResiduals
#pragma HLS PIPELINE II=1
    f[i] = f_new[i];
  }
  cost = cost_new;
}

}  // namespace lmhls
