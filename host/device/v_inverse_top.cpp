#include "host/device/v_inverse_top.hpp"

#include <algorithm>
#include <string>

#include "hls/sba/s_tile_engine.hpp"
#include "host/device/shipped_tops.hpp"  // generated from hls/tops/shipped_tops.txt
#include "host/device/run_top.hpp"
#include "host/device/top_table.hpp"

namespace lmhls::device {
namespace {

// The signature every inverse top shares (hls/tops/templates/sba_vinv.hpp.in), its arrays as pointers.
template <class T>
using VInverseTopFunction = int (*)(int, T, int, T, T, const AxiWord512<T>*, AxiWord512<T>*);

using VInverseTops = TopTable<VInverseTop, VInverseTopFunction>;

const VInverseTops& v_inverse_table() {
  static const VInverseTops t = [] {
    VInverseTops out;
#define LMHLS_ADD_VINV_TOP(name, scalar, parts) \
  out.add(VInverseTop{#name, sizeof(scalar) == 4, tops::name##_config::kMaxPoints}, &name, parts);
    LMHLS_SHIPPED_VINV_TOPS(LMHLS_ADD_VINV_TOP)
#undef LMHLS_ADD_VINV_TOP
    return out;
  }();
  return t;
}

}  // namespace

const std::vector<VInverseTop>& shipped_v_inverse_tops() { return v_inverse_table().tops; }

const VInverseTop& v_inverse_top_for(bool single_precision, Part part) {
  return v_inverse_table().for_part(single_precision, part, "inverse");
}

template <class T>
VInverseDevice<T>::VInverseDevice(const DeviceOptions& options, int points)
    : options_(options), top_(v_inverse_top_for(sizeof(T) == 4, options.part)), n_(points),
      calls_((points + top_.max_points - 1) / top_.max_points) {
  typedef sba::VInverseWords<T> Wd;
  in_.resize(static_cast<std::size_t>(std::min(top_.max_points, n_)) * Wd::kBlock);  // the largest call's
  out_.resize(in_.size());
  const long bytes = static_cast<long>(sizeof(AxiWord512<T>)) * Wd::kBlock * n_;
  bytes_.to_device = bytes;
  bytes_.from_device = bytes;
}

template <class T>
bool VInverseDevice<T>::run(const T* v, const sba::Damping<T>& damping, T* vinv) {
  moved_ = TransferBytes{};
  typedef sba::VInverseWords<T> Wd;
  bool ok = true;
  for (int first = 0, c = 0; first < n_; first += top_.max_points, ++c) {
    int n = std::min(top_.max_points, n_ - first);
    sba::pack_blocks<T, sba::kVBlock, 1>(n, v + sba::kVBlock * static_cast<long>(first), in_.data());
    T mu = damping.mu, lo = damping.lo, hi = damping.hi;
    int mode = static_cast<int>(damping.mode);
    const std::size_t bytes = sizeof(AxiWord512<T>) * Wd::kBlock * static_cast<std::size_t>(n);
    using K = TopArg::Kind;
    TopCall tc{top_.name,
               {{K::kScalar, "n", &n, sizeof n},
                {K::kScalar, "mu", &mu, sizeof mu},
                {K::kScalar, "damping", &mode, sizeof mode},
                {K::kScalar, "lo", &lo, sizeof lo},
                {K::kScalar, "hi", &hi, sizeof hi},
                {K::kIn, "v", in_.data(), bytes},
                {K::kOut, "vinv", out_.data(), bytes}},
               0};
    run_top_call(options_, tc, [&] {
      return v_inverse_table().csim_entry<T>(top_.name, "inverse")(
          n, mu, mode, lo, hi, in_.data(), out_.data());
    });
    moved_ += transfer_bytes(tc);
    if (tc.status == static_cast<int>(sba::SbaStatus::kSingular))
      ok = false;
    else
      require_ok_status(tc, c, calls_);
    sba::unpack_blocks<T, sba::kVBlock, 1>(n, out_.data(), vinv + sba::kVBlock * static_cast<long>(first));
  }
  return ok;
}

template class VInverseDevice<float>;
template class VInverseDevice<double>;

}  // namespace lmhls::device
