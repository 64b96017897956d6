#include "host/device/camera_blocks_top.hpp"

#include <algorithm>
#include <string>

#include "hls/sba/s_tile_engine.hpp"
#include "host/device/run_top.hpp"
#include "host/device/shipped_tops.hpp"  // generated from hls/tops/shipped_tops.txt
#include "host/device/top_table.hpp"

namespace lmhls::device {
namespace {

// The signature every camera-blocks top shares (hls/tops/templates/sba_camblocks.hpp.in), its arrays as
// pointers.
template <class T>
using CameraBlocksTopFunction = int (*)(int, const int*, const AxiWord512<T>*, AxiWord512<T>*, AxiWord512<T>*,
                                        AxiWord512<T>*, AxiWord512<T>*);

using CameraBlocksTops = TopTable<CameraBlocksTop, CameraBlocksTopFunction>;

const CameraBlocksTops& camera_blocks_table() {
  static const CameraBlocksTops t = [] {
    CameraBlocksTops out;
#define LMHLS_ADD_CAMBLOCKS_TOP(name, scalar, parts) \
  out.add(CameraBlocksTop{#name, sizeof(scalar) == 4, tops::name##_config::kMaxCameras, tops::name##_config::kMaxObs}, &name, parts);
    LMHLS_SHIPPED_CAMBLOCKS_TOPS(LMHLS_ADD_CAMBLOCKS_TOP)
#undef LMHLS_ADD_CAMBLOCKS_TOP
    return out;
  }();
  return t;
}

}  // namespace

const std::vector<CameraBlocksTop>& shipped_camera_blocks_tops() { return camera_blocks_table().tops; }

const CameraBlocksTop& camera_blocks_top_for(bool single_precision, Part part) {
  return camera_blocks_table().for_part(single_precision, part, "camera-blocks");
}

template <class T>
CameraBlocksDevice<T>::CameraBlocksDevice(const DeviceOptions& options, const CameraRunLayout& layout,
                                          Placement placement)
    : options_(options),
      top_(camera_blocks_top_for(sizeof(T) == 4, options.part)),
      plan_(plan_camera_runs(top_.name, top_.max_cameras, top_.max_obs, top_.max_obs, layout)) {
  typedef sba::CameraBlocksWords<T> Wd;
  const std::size_t calls_cameras = largest_call(plan_, [](const CameraRunCall& c) { return c.counts.size(); });
  const std::size_t calls_obs = largest_call(plan_, [](const CameraRunCall& c) { return c.obs_local.size(); });
  counts_.resize(calls_cameras);
  jac_.resize(calls_obs * Wd::kRecord);
  const long nnz = layout.m > 0 ? layout.cam_ptr[static_cast<std::size_t>(layout.m)] : 0;
  w_words_ = ResidentArray<AxiWord512<T>>(options, static_cast<std::size_t>(nnz) * Wd::kBlock, HostCopy::kKept, placement);
  pt_.resize(calls_obs * Wd::kPointTerm);
  pt_all_.resize(static_cast<std::size_t>(layout.m > 0 ? layout.cam_ptr[static_cast<std::size_t>(layout.m)] : 0) *
                 Wd::kPointTerm);
  u_.resize(calls_cameras * Wd::kTile);
  eps_a_.resize(calls_cameras * Wd::kCamera);
  const long word = sizeof(AxiWord512<T>);
  for (const CameraRunCall& c : plan_) {
    const long mc = static_cast<long>(c.counts.size()), no = static_cast<long>(c.obs_local.size());
    const long out = word * ((Wd::kBlock + Wd::kPointTerm) * no + (Wd::kTile + Wd::kCamera) * mc);
    bytes_.to_device += 4 * mc + word * Wd::kRecord * no;
    bytes_.from_device += out;
    // The records are on the board already, unless they go through the host.
    bytes_from_records_.to_device += 4 * mc + (placement == Placement::kBoard ? 0 : word * Wd::kRecord * no);
    bytes_from_records_.from_device += out;
  }
}

template <class T>
void CameraBlocksDevice<T>::run(const T* A, const T* B, const T* error, T* U, T* W, T* eps_a) {
  moved_ = TransferBytes{};
  typedef sba::CameraBlocksWords<T> Wd;
  for (std::size_t c = 0; c < plan_.size(); ++c) {
    const CameraRunCall& call = plan_[c];
    const std::size_t no = call.obs_local.size();
    sba::pack_jacobian_records<T>(call.first_obs, static_cast<long>(no), A, B, error, jac_.data());
    call_top(c, TopArg{TopArg::Kind::kIn, "jac", jac_.data(), sizeof(AxiWord512<T>) * Wd::kRecord * no}, U, W, eps_a);
  }
}

template <class T>
void CameraBlocksDevice<T>::run_records(const ResidentArray<AxiWord512<T>>& records, T* U, T* W, T* eps_a) {
  moved_ = TransferBytes{};
  typedef sba::CameraBlocksWords<T> Wd;
  // Each call reads its observations' range of the records in place.
  for (std::size_t c = 0; c < plan_.size(); ++c)
    call_top(c, records.read("jac", Wd::kRecord * static_cast<std::size_t>(plan_[c].first_obs),
                            Wd::kRecord * plan_[c].obs_local.size()),
             U, W, eps_a);
}

template <class T>
void CameraBlocksDevice<T>::call_top(std::size_t c, const TopArg& jac_arg, T* U, T* W, T* eps_a) {
  typedef sba::CameraBlocksWords<T> Wd;
  const CameraRunCall& call = plan_[c];
  int m = static_cast<int>(call.counts.size());
  const long no = static_cast<long>(call.obs_local.size());
  std::copy(call.counts.begin(), call.counts.end(), counts_.begin());
  const std::size_t word = sizeof(AxiWord512<T>), mc = call.counts.size();
  // W stays on the board for the Y-block top and comes back once for the host's S-tile and
  // back-substitution packing.
  const std::size_t first_w = Wd::kBlock * static_cast<std::size_t>(call.first_obs);
  AxiWord512<T>* w = w_words_.host_at(first_w);
  using K = TopArg::Kind;
  TopCall tc{top_.name,
             {{K::kScalar, "m", &m, sizeof m},
              {K::kIn, "obs_count", counts_.data(), mc * sizeof(int)},
              jac_arg,  // read only
              w_words_.written("w", first_w, Wd::kBlock * static_cast<std::size_t>(no)),
              {K::kOut, "pt", pt_.data(), word * Wd::kPointTerm * static_cast<std::size_t>(no)},
              {K::kOut, "u", u_.data(), word * Wd::kTile * mc},
              {K::kOut, "eps_a", eps_a_.data(), word * Wd::kCamera * mc}},
             0};
  const AxiWord512<T>* jac = static_cast<const AxiWord512<T>*>(jac_arg.data);
  run_top_call(options_, tc, [&] {
    return camera_blocks_table().csim_entry<T>(top_.name, "camera-blocks")(m, counts_.data(), jac, w, pt_.data(),
                                                                          u_.data(), eps_a_.data());
  });
  moved_ += transfer_bytes(tc);
  require_ok_status(tc, static_cast<int>(c), static_cast<int>(plan_.size()));
  sba::unpack_blocks<T, sba::kWBlock, 1>(no, w, W + sba::kWBlock * static_cast<long>(call.first_obs));
  std::copy(pt_.begin(), pt_.begin() + Wd::kPointTerm * no,
            pt_all_.begin() + Wd::kPointTerm * static_cast<long>(call.first_obs));
  sba::unpack_blocks<T, sba::kUBlock, 1>(m, u_.data(), U + sba::kUBlock * static_cast<long>(call.first_camera));
  sba::unpack_blocks<T, sba::kCnp, 1>(m, eps_a_.data(), eps_a + sba::kCnp * static_cast<long>(call.first_camera));
}

template class CameraBlocksDevice<float>;
template class CameraBlocksDevice<double>;

}  // namespace lmhls::device
