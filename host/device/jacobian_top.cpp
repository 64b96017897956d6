#include "host/device/jacobian_top.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hls/sba/s_tile_engine.hpp"
#include "host/device/run_top.hpp"
#include "host/device/shipped_tops.hpp"  // generated from hls/tops/shipped_tops.txt
#include "host/device/top_table.hpp"

namespace lmhls::device {
namespace {

// The signature every linearisation top shares (hls/tops/templates/sba_jacobian.hpp.in), its arrays as
// pointers.
template <class T>
using JacobianTopFunction = int (*)(int, int, const int*, const int*, const AxiWord512<T>*, const AxiWord512<T>*,
                                    const sba::ObservedPoint<T>*, int, T, AxiWord512<T>*, double*);

using JacobianTops = TopTable<JacobianTop, JacobianTopFunction>;

const JacobianTops& jacobian_table() {
  static const JacobianTops t = [] {
    JacobianTops out;
#define LMHLS_ADD_JACOBIAN_TOP(name, scalar, parts)                                                                      \
  out.add(JacobianTop{#name, sizeof(scalar) == 4, tops::name##_config::kMaxCameras, tops::name##_config::kMaxObs, \
                      tops::name##_config::kMaxPoints, tops::name##_config::kTermII},                            \
          &name, parts);
    LMHLS_SHIPPED_JACOBIAN_TOPS(LMHLS_ADD_JACOBIAN_TOP)
#undef LMHLS_ADD_JACOBIAN_TOP
    return out;
  }();
  return t;
}

}  // namespace

const std::vector<JacobianTop>& shipped_jacobian_tops() { return jacobian_table().tops; }

const JacobianTop& jacobian_top_for(bool single_precision, Part part) {
  return jacobian_table().for_part(single_precision, part, "linearisation");
}

template <class T>
JacobianDevice<T>::JacobianDevice(const DeviceOptions& options, const CameraRunLayout& layout, const T* measured,
                                  Placement placement)
    : options_(options),
      top_(jacobian_top_for(sizeof(T) == 4, options.part)),
      plan_(plan_camera_runs(top_.name, top_.max_cameras, top_.max_obs, top_.max_points, layout)) {
  typedef sba::JacobianWords<T> Wd;
  const long nnz = layout.m > 0 ? layout.cam_ptr[static_cast<std::size_t>(layout.m)] : 0;
  measured_all_.resize(static_cast<std::size_t>(nnz));
  for (long o = 0; o < nnz; ++o)
    for (int k = 0; k < sba::kMnp; ++k) measured_all_[static_cast<std::size_t>(o)].v[k] = measured[sba::kMnp * o + k];
  const std::size_t calls_cameras = largest_call(plan_, [](const CameraRunCall& c) { return c.counts.size(); });
  const std::size_t calls_obs = largest_call(plan_, [](const CameraRunCall& c) { return c.obs_local.size(); });
  const std::size_t calls_points = largest_call(plan_, [](const CameraRunCall& c) { return c.points.size(); });
  counts_.resize(calls_cameras);
  obs_point_.resize(calls_obs);
  cameras_.resize(calls_cameras * Wd::kCamera);
  points_.resize(calls_points);
  measured_.resize(calls_obs);
  record_words_ = static_cast<std::size_t>(nnz) * Wd::kRecord;
  placement_ = placement;
  const long word = sizeof(AxiWord512<T>), meas = sizeof(sba::ObservedPoint<T>);
  for (const CameraRunCall& c : plan_) {
    const long mc = static_cast<long>(c.counts.size()), no = static_cast<long>(c.obs_local.size());
    bytes_.to_device += 4 * mc + 4 * no + word * (mc * Wd::kCamera + static_cast<long>(c.points.size())) + meas * no;
    // The call's cost, and its records unless they stay on the board.
    bytes_.from_device += 8 + (placement == Placement::kBoard ? 0 : word * Wd::kRecord * no);
  }
}

template <class T>
sba::SbaStatus JacobianDevice<T>::run(const T* cameras, const T* points, RobustLoss loss, T loss_scale,
                                      ResidentArray<AxiWord512<T>>& records, sba::CostSum* cost) {
  moved_ = TransferBytes{};
  typedef sba::JacobianWords<T> Wd;
  sba::SbaStatus worst = sba::SbaStatus::kOk;
  double total = 0;
  for (std::size_t c = 0; c < plan_.size(); ++c) {
    const CameraRunCall& call = plan_[c];
    int m = static_cast<int>(call.counts.size()), np = static_cast<int>(call.points.size());
    int loss_kind = static_cast<int>(loss);
    T scale = loss_scale;
    double call_cost = 0;
    const long no = static_cast<long>(call.obs_local.size());
    std::copy(call.counts.begin(), call.counts.end(), counts_.begin());
    std::copy(call.obs_local.begin(), call.obs_local.end(), obs_point_.begin());
    sba::pack_blocks<T, sba::kCnp, 1>(m, cameras + sba::kCnp * static_cast<long>(call.first_camera), cameras_.data());
    for (int l = 0; l < np; ++l)
      sba::pack_blocks<T, sba::kPnp, 1>(1, points + sba::kPnp * static_cast<long>(call.points[static_cast<std::size_t>(l)]),
                                        &points_[static_cast<std::size_t>(l)]);
    std::copy(measured_all_.begin() + call.first_obs, measured_all_.begin() + call.first_obs + no, measured_.begin());
    const std::size_t word = sizeof(AxiWord512<T>), mc = call.counts.size();
    // The top writes the call's records in place: its observations' range of the whole problem's.
    const std::size_t first_word = Wd::kRecord * static_cast<std::size_t>(call.first_obs);
    AxiWord512<T>* jac = records.host_at(first_word);
    using K = TopArg::Kind;
    TopCall tc{top_.name,
               {{K::kScalar, "m", &m, sizeof m},
                {K::kScalar, "np", &np, sizeof np},
                {K::kIn, "obs_count", counts_.data(), mc * sizeof(int)},
                {K::kIn, "obs_point", obs_point_.data(), call.obs_local.size() * sizeof(int)},
                {K::kIn, "cameras", cameras_.data(), word * Wd::kCamera * mc},
                {K::kIn, "points", points_.data(), word * call.points.size()},
                {K::kIn, "measured", measured_.data(), sizeof(sba::ObservedPoint<T>) * static_cast<std::size_t>(no)},
                {K::kScalar, "loss", &loss_kind, sizeof loss_kind},
                {K::kScalar, "loss_scale", &scale, sizeof scale},
                records.written("jac", first_word, Wd::kRecord * static_cast<std::size_t>(no)),
                {K::kOut, "cost", &call_cost, sizeof call_cost}},
               0};
    run_top_call(options_, tc, [&] {
      return jacobian_table().csim_entry<T>(top_.name, "linearisation")(m, np, counts_.data(), obs_point_.data(),
                                                                       cameras_.data(), points_.data(), measured_.data(),
                                                                       loss_kind, scale, jac, &call_cost);
    });
    moved_ += transfer_bytes(tc);
    // A cost that is not finite is the evaluation's answer (the step is then rejected), as the template's;
    // any other status is a fault of the call.
    const sba::SbaStatus st = static_cast<sba::SbaStatus>(tc.status);
    if (st == sba::SbaStatus::kNonFinite)
      worst = st;
    else if (st == sba::SbaStatus::kCostOverflow && worst == sba::SbaStatus::kOk)
      worst = st;
    else if (st != sba::SbaStatus::kOk)
      require_ok_status(tc, static_cast<int>(c), static_cast<int>(plan_.size()));
    total += call_cost;
  }
  *cost = total;
  // Calls whose costs are finite can still sum past the range (as the template's one sum can).
  if (worst == sba::SbaStatus::kOk && !std::isfinite(total))
    worst = loss == RobustLoss::kNone ? sba::SbaStatus::kCostOverflow : sba::SbaStatus::kNonFinite;
  return worst;
}

template class JacobianDevice<float>;
template class JacobianDevice<double>;

}  // namespace lmhls::device
