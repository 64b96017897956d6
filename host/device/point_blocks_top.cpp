#include "host/device/point_blocks_top.hpp"

#include <algorithm>
#include <string>

#include "hls/sba/camera_blocks.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "host/device/run_top.hpp"
#include "host/device/shipped_tops.hpp"  // generated from hls/tops/shipped_tops.txt
#include "host/device/top_table.hpp"

namespace lmhls::device {
namespace {

// The signature every point-blocks top shares (hls/tops/templates/sba_ptblocks.hpp.in), its arrays as
// pointers.
template <class T>
using PointBlocksTopFunction = int (*)(int, const int*, const int*, const AxiWord512<T>*, AxiWord512<T>*,
                                       AxiWord512<T>*);

using PointBlocksTops = TopTable<PointBlocksTop, PointBlocksTopFunction>;

const PointBlocksTops& point_blocks_table() {
  static const PointBlocksTops t = [] {
    PointBlocksTops out;
#define LMHLS_ADD_PTBLOCKS_TOP(name, scalar, parts)                                                                 \
  out.add(PointBlocksTop{#name, sizeof(scalar) == 4, tops::name##_config::kMaxPoints,                       \
                         tops::name##_config::kMaxTerms, tops::name##_config::kMaxObs},                       \
          &name, parts);
    LMHLS_SHIPPED_PTBLOCKS_TOPS(LMHLS_ADD_PTBLOCKS_TOP)
#undef LMHLS_ADD_PTBLOCKS_TOP
    return out;
  }();
  return t;
}

}  // namespace

const std::vector<PointBlocksTop>& shipped_point_blocks_tops() { return point_blocks_table().tops; }

const PointBlocksTop& point_blocks_top_for(bool single_precision, Part part) {
  return point_blocks_table().for_part(single_precision, part, "point-blocks");
}

template <class T>
PointBlocksDevice<T>::PointBlocksDevice(const DeviceOptions& options, const PointRunLayout& layout)
    : options_(options),
      top_(point_blocks_top_for(sizeof(T) == 4, options.part)),
      plan_(plan_point_runs(top_.name, top_.max_points, std::min(top_.max_terms, top_.max_obs),
                            sba::point_block_lanes<T, Kintex7Fpu200<T>>(), layout)) {
  typedef sba::PointBlocksWords<T> Wd;
  static_assert(Wd::kTerm == sba::CameraBlocksWords<T>::kPointTerm, "the camera blocks' point-term words");
  const std::size_t calls_points = largest_call(plan_, [](const PointRunCall& c) { return c.counts.size(); });
  const std::size_t calls_terms = largest_call(plan_, [](const PointRunCall& c) { return c.obs.size(); });
  counts_.resize(calls_points);
  terms_.resize(calls_terms);
  pt_.resize(calls_terms * Wd::kTerm);
  v_.resize(calls_points * Wd::kV);
  eps_b_.resize(calls_points);
  const long word = sizeof(AxiWord512<T>);
  for (const PointRunCall& c : plan_) {
    const long np = static_cast<long>(c.counts.size()), nt = static_cast<long>(c.obs.size());
    bytes_.to_device += 4 * np + 4 * nt + word * Wd::kTerm * nt;
    bytes_.from_device += word * (Wd::kV + 1) * np;
  }
}

template <class T>
void PointBlocksDevice<T>::run(const AxiWord512<T>* point_terms, T* V, T* eps_b) {
  moved_ = TransferBytes{};
  typedef sba::PointBlocksWords<T> Wd;
  for (std::size_t c = 0; c < plan_.size(); ++c) {
    const PointRunCall& call = plan_[c];
    int n = static_cast<int>(call.counts.size());
    const std::size_t nt = call.obs.size();
    std::copy(call.counts.begin(), call.counts.end(), counts_.begin());
    for (std::size_t t = 0; t < nt; ++t) {
      terms_[t] = static_cast<int>(t);
      std::copy(point_terms + Wd::kTerm * static_cast<long>(call.obs[t]),
                point_terms + Wd::kTerm * (static_cast<long>(call.obs[t]) + 1), &pt_[Wd::kTerm * t]);
    }
    const std::size_t word = sizeof(AxiWord512<T>);
    using K = TopArg::Kind;
    TopCall tc{top_.name,
               {{K::kScalar, "n", &n, sizeof n},
                {K::kIn, "term_count", counts_.data(), call.counts.size() * sizeof(int)},
                {K::kIn, "terms", terms_.data(), nt * sizeof(int)},
                {K::kIn, "pt", pt_.data(), word * Wd::kTerm * nt},
                {K::kOut, "v", v_.data(), word * Wd::kV * call.counts.size()},
                {K::kOut, "eps_b", eps_b_.data(), word * call.counts.size()}},
               0};
    run_top_call(options_, tc, [&] {
      return point_blocks_table().csim_entry<T>(top_.name, "point-blocks")(n, counts_.data(), terms_.data(), pt_.data(), v_.data(),
                                                              eps_b_.data());
    });
    moved_ += transfer_bytes(tc);
    require_ok_status(tc, static_cast<int>(c), static_cast<int>(plan_.size()));
    sba::unpack_blocks<T, sba::kVBlock, 1>(n, v_.data(), V + sba::kVBlock * static_cast<long>(call.first_point));
    sba::unpack_blocks<T, sba::kPnp, 1>(n, eps_b_.data(), eps_b + sba::kPnp * static_cast<long>(call.first_point));
  }
}

template class PointBlocksDevice<float>;
template class PointBlocksDevice<double>;

}  // namespace lmhls::device
