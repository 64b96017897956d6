#include "host/device/y_blocks_top.hpp"

#include <algorithm>
#include <string>

#include "hls/sba/call_runs.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "host/device/shipped_tops.hpp"  // generated from hls/tops/shipped_tops.txt
#include "host/device/run_top.hpp"
#include "host/device/top_table.hpp"

namespace lmhls::device {
namespace {

// The signature every Y-block top shares (hls/tops/templates/sba_yblocks.hpp.in), its arrays as pointers.
template <class T>
using YBlocksTopFunction = int (*)(int, int, const int*, const AxiWord512<T>*, const AxiWord512<T>*, AxiWord512<T>*);

using YBlocksTops = TopTable<YBlocksTop, YBlocksTopFunction>;

const YBlocksTops& y_blocks_table() {
  static const YBlocksTops t = [] {
    YBlocksTops out;
#define LMHLS_ADD_YBLOCKS_TOP(name, scalar, parts)                                                                     \
  out.add(YBlocksTop{#name, sizeof(scalar) == 4, tops::name##_config::kMaxObs, tops::name##_config::kMaxPoints}, \
          &name, parts);
    LMHLS_SHIPPED_YBLOCKS_TOPS(LMHLS_ADD_YBLOCKS_TOP)
#undef LMHLS_ADD_YBLOCKS_TOP
    return out;
  }();
  return t;
}

}  // namespace

const std::vector<YBlocksTop>& shipped_y_blocks_tops() { return y_blocks_table().tops; }

const YBlocksTop& y_blocks_top_for(bool single_precision, Part part) {
  return y_blocks_table().for_part(single_precision, part, "Y-block");
}

template <class T>
YBlocksDevice<T>::YBlocksDevice(const DeviceOptions& options, const CameraRunLayout& layout, Placement placement)
    : options_(options),
      top_(y_blocks_top_for(sizeof(T) == 4, options.part)),
      plan_(plan_camera_runs(top_.name, sba::kCameraRunCameras, top_.max_obs, top_.max_points, layout)) {
  typedef sba::YWords<T> Wd;
  const std::size_t calls_obs = largest_call(plan_, [](const CameraRunCall& c) { return c.obs_local.size(); });
  const std::size_t calls_points = largest_call(plan_, [](const CameraRunCall& c) { return c.points.size(); });
  obs_point_.resize(calls_obs);
  w_.resize(calls_obs * Wd::kBlock);
  vinv_.resize(calls_points * Wd::kVinv);
  const long nnz = layout.m > 0 ? layout.cam_ptr[static_cast<std::size_t>(layout.m)] : 0;
  y_words_ = ResidentArray<AxiWord512<T>>(options, static_cast<std::size_t>(nnz) * Wd::kBlock, HostCopy::kKept, placement);
  const long word = sizeof(AxiWord512<T>);
  for (const CameraRunCall& c : plan_) {
    const long no = static_cast<long>(c.obs_local.size());
    const long indices_and_vinv = 4 * no + word * static_cast<long>(c.points.size()) * Wd::kVinv;
    bytes_.to_device += indices_and_vinv + word * no * Wd::kBlock;
    bytes_.from_device += word * no * Wd::kBlock;
    bytes_resident_.to_device += indices_and_vinv + (placement == Placement::kBoard ? 0 : word * no * Wd::kBlock);
    bytes_resident_.from_device += word * no * Wd::kBlock;
  }
}

template <class T>
void YBlocksDevice<T>::run(const T* w, const T* vinv, T* y) {
  moved_ = TransferBytes{};
  typedef sba::YWords<T> Wd;
  for (std::size_t c = 0; c < plan_.size(); ++c) {
    const CameraRunCall& call = plan_[c];
    const std::size_t n = call.obs_local.size();
    sba::pack_blocks<T, sba::kWBlock, 1>(static_cast<long>(n), w + sba::kWBlock * static_cast<long>(call.first_obs),
                                         w_.data());
    call_top(c, TopArg{TopArg::Kind::kIn, "w", w_.data(), sizeof(AxiWord512<T>) * Wd::kBlock * n}, vinv, y);
  }
}

template <class T>
void YBlocksDevice<T>::run_resident(const ResidentArray<AxiWord512<T>>& w_words, const T* vinv, T* y) {
  moved_ = TransferBytes{};
  typedef sba::YWords<T> Wd;
  for (std::size_t c = 0; c < plan_.size(); ++c)
    call_top(c, w_words.read("w", Wd::kBlock * static_cast<std::size_t>(plan_[c].first_obs),
                            Wd::kBlock * plan_[c].obs_local.size()),
             vinv, y);
}

template <class T>
void YBlocksDevice<T>::call_top(std::size_t c, const TopArg& w_arg, const T* vinv, T* y) {
  typedef sba::YWords<T> Wd;
  const CameraRunCall& call = plan_[c];
  int n = static_cast<int>(call.obs_local.size()), np = static_cast<int>(call.points.size());
  std::copy(call.obs_local.begin(), call.obs_local.end(), obs_point_.begin());
  for (int l = 0; l < np; ++l)
    sba::pack_blocks<T, sba::kVBlock, 1>(1, vinv + sba::kVBlock * static_cast<long>(call.points[l]),
                                         &vinv_[static_cast<std::size_t>(Wd::kVinv) * l]);
  const std::size_t word = sizeof(AxiWord512<T>), first_y = Wd::kBlock * static_cast<std::size_t>(call.first_obs);
  AxiWord512<T>* y_call = y_words_.host_at(first_y);
  const AxiWord512<T>* w = static_cast<const AxiWord512<T>*>(w_arg.data);
  using K = TopArg::Kind;
  TopCall tc{top_.name,
             {{K::kScalar, "n", &n, sizeof n},
              {K::kScalar, "np", &np, sizeof np},
              {K::kIn, "obs_point", obs_point_.data(), call.obs_local.size() * sizeof(int)},
              w_arg,
              {K::kIn, "vinv", vinv_.data(), word * Wd::kVinv * call.points.size()},
              y_words_.written("y", first_y, Wd::kBlock * static_cast<std::size_t>(n))},
             0};
  run_top_call(options_, tc, [&] {
    return y_blocks_table().csim_entry<T>(top_.name, "Y-block")(n, np, obs_point_.data(), w, vinv_.data(), y_call);
  });
  moved_ += transfer_bytes(tc);
  require_ok_status(tc, c, static_cast<int>(plan_.size()));
  sba::unpack_blocks<T, sba::kWBlock, 1>(n, y_call, y + sba::kWBlock * static_cast<long>(call.first_obs));
}

template class YBlocksDevice<float>;
template class YBlocksDevice<double>;

}  // namespace lmhls::device
