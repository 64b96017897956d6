#include "host/device/e_rhs_top.hpp"

#include <algorithm>
#include <string>

#include "hls/sba/s_tile_engine.hpp"
#include "host/device/shipped_tops.hpp"  // generated from hls/tops/shipped_tops.txt
#include "host/device/run_top.hpp"
#include "host/device/top_table.hpp"

namespace lmhls::device {
namespace {

// The signature every right-hand-side top shares (hls/tops/templates/sba_erhs.hpp.in), its arrays as
// pointers.
template <class T>
using ERhsTopFunction = int (*)(int, int, const int*, const int*, const AxiWord512<T>*, const AxiWord512<T>*,
                                const AxiWord512<T>*, AxiWord512<T>*);

using ERhsTops = TopTable<ERhsTop, ERhsTopFunction>;

const ERhsTops& e_rhs_table() {
  static const ERhsTops t = [] {
    ERhsTops out;
#define LMHLS_ADD_ERHS_TOP(name, scalar, parts)                                                                      \
  out.add(ERhsTop{#name, sizeof(scalar) == 4, tops::name##_config::kMaxCameras, tops::name##_config::kMaxObs, \
                  tops::name##_config::kMaxPoints},                                                          \
          &name, parts);
    LMHLS_SHIPPED_ERHS_TOPS(LMHLS_ADD_ERHS_TOP)
#undef LMHLS_ADD_ERHS_TOP
    return out;
  }();
  return t;
}

}  // namespace

const std::vector<ERhsTop>& shipped_e_rhs_tops() { return e_rhs_table().tops; }

const ERhsTop& e_rhs_top_for(bool single_precision, Part part) {
  return e_rhs_table().for_part(single_precision, part, "right-hand-side");
}


template <class T>
ERhsDevice<T>::ERhsDevice(const DeviceOptions& options, const CameraRunLayout& layout)
    : options_(options),
      top_(e_rhs_top_for(sizeof(T) == 4, options.part)),
      plan_(plan_camera_runs(top_.name, top_.max_cameras, top_.max_obs, top_.max_points, layout)) {
  typedef sba::ERhsWords<T> Wd;
  const std::size_t calls_cameras = largest_call(plan_, [](const CameraRunCall& c) { return c.counts.size(); });
  const std::size_t calls_obs = largest_call(plan_, [](const CameraRunCall& c) { return c.obs_local.size(); });
  const std::size_t calls_points = largest_call(plan_, [](const CameraRunCall& c) { return c.points.size(); });
  counts_.resize(calls_cameras);
  obs_point_.resize(calls_obs);
  y_.resize(calls_obs * Wd::kBlock);
  eps_b_.resize(calls_points);
  eps_a_.resize(calls_cameras * Wd::kCamera);
  e_.resize(eps_a_.size());
  const long word = sizeof(AxiWord512<T>);
  for (const CameraRunCall& c : plan_) {
    const long mc = static_cast<long>(c.counts.size()), no = static_cast<long>(c.obs_local.size());
    const long rest = 4 * mc + 4 * no + word * (static_cast<long>(c.points.size()) + mc * Wd::kCamera);
    bytes_.to_device += rest + word * no * Wd::kBlock;
    bytes_.from_device += word * mc * Wd::kCamera;
    y_bytes_ += word * no * Wd::kBlock;
  }
}

template <class T>
void ERhsDevice<T>::run(const T* eps_a, const T* y, const T* eps_b, T* e) {
  moved_ = TransferBytes{};
  typedef sba::ERhsWords<T> Wd;
  for (std::size_t c = 0; c < plan_.size(); ++c) {
    const CameraRunCall& call = plan_[c];
    const std::size_t no = call.obs_local.size();
    sba::pack_blocks<T, sba::kWBlock, 1>(static_cast<long>(no), y + sba::kWBlock * static_cast<long>(call.first_obs),
                                         y_.data());
    call_top(c, TopArg{TopArg::Kind::kIn, "y", y_.data(), sizeof(AxiWord512<T>) * Wd::kBlock * no}, eps_a, eps_b, e);
  }
}

template <class T>
void ERhsDevice<T>::run_resident(const T* eps_a, const ResidentArray<AxiWord512<T>>& y_words, const T* eps_b, T* e) {
  moved_ = TransferBytes{};
  typedef sba::ERhsWords<T> Wd;
  for (std::size_t c = 0; c < plan_.size(); ++c)
    call_top(c, y_words.read("y", Wd::kBlock * static_cast<std::size_t>(plan_[c].first_obs),
                            Wd::kBlock * plan_[c].obs_local.size()),
             eps_a, eps_b, e);
}

template <class T>
void ERhsDevice<T>::call_top(std::size_t c, const TopArg& y_arg, const T* eps_a, const T* eps_b, T* e) {
  typedef sba::ERhsWords<T> Wd;
  const CameraRunCall& call = plan_[c];
  int m = static_cast<int>(call.counts.size()), np = static_cast<int>(call.points.size());
  std::copy(call.counts.begin(), call.counts.end(), counts_.begin());
  std::copy(call.obs_local.begin(), call.obs_local.end(), obs_point_.begin());
  for (int l = 0; l < np; ++l)
    sba::pack_blocks<T, sba::kPnp, 1>(1, eps_b + sba::kPnp * static_cast<long>(call.points[l]), &eps_b_[l]);
  sba::pack_blocks<T, sba::kCnp, 1>(m, eps_a + sba::kCnp * static_cast<long>(call.first_camera), eps_a_.data());
  const std::size_t word = sizeof(AxiWord512<T>);
  const AxiWord512<T>* y = static_cast<const AxiWord512<T>*>(y_arg.data);
  using K = TopArg::Kind;
  TopCall tc{top_.name,
             {{K::kScalar, "m", &m, sizeof m},
              {K::kScalar, "np", &np, sizeof np},
              {K::kIn, "obs_count", counts_.data(), call.counts.size() * sizeof(int)},
              {K::kIn, "obs_point", obs_point_.data(), call.obs_local.size() * sizeof(int)},
              y_arg,
              {K::kIn, "eps_b", eps_b_.data(), word * call.points.size()},
              {K::kIn, "eps_a", eps_a_.data(), word * Wd::kCamera * call.counts.size()},
              {K::kOut, "e", e_.data(), word * Wd::kCamera * call.counts.size()}},
             0};
  run_top_call(options_, tc, [&] {
    return e_rhs_table().csim_entry<T>(top_.name, "right-hand-side")(m, np, counts_.data(), obs_point_.data(), y,
                                                                    eps_b_.data(), eps_a_.data(), e_.data());
  });
  moved_ += transfer_bytes(tc);
  require_ok_status(tc, c, static_cast<int>(plan_.size()));
  sba::unpack_blocks<T, sba::kCnp, 1>(m, e_.data(), e + sba::kCnp * static_cast<long>(call.first_camera));
}

template class ERhsDevice<float>;
template class ERhsDevice<double>;

}  // namespace lmhls::device
