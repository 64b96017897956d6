#include "host/device/s_tile_top.hpp"

#include <algorithm>
#include <string>

#include "host/device/shipped_tops.hpp"  // generated from hls/tops/shipped_tops.txt
#include "host/device/run_top.hpp"
#include "host/device/top_table.hpp"

namespace lmhls::device {
namespace {

// The signature every S-tile top shares (hls/tops/templates/sba_stile.hpp.in), its arrays as pointers.
template <class T>
using STileTopFunction = int (*)(int, int, const sba::STilePair*, const sba::STileTerm*, const AxiWord512<T>*,
                                 const AxiWord512<T>*, const AxiWord512<T>*, AxiWord512<T>*);

using STileTops = TopTable<STileTop, STileTopFunction>;

const STileTops& table() {
  static const STileTops t = [] {
    STileTops out;
#define LMHLS_ADD_SBA_TOP(name, scalar)                                                                     \
  out.add(STileTop{#name, sizeof(scalar) == 4, tops::name##_config::kMaxCameras, tops::name##_config::kMaxObs, \
                   tops::name##_config::kMaxPairs, tops::name##_config::kMaxTerms,                           \
                   tops::name##_config::kMaxRowObs, tops::name##_config::kTermII},                           \
          &name);
    LMHLS_SHIPPED_SBA_TOPS(LMHLS_ADD_SBA_TOP)
#undef LMHLS_ADD_SBA_TOP
    return out;
  }();
  return t;
}

}  // namespace

const std::vector<STileTop>& shipped_s_tile_tops() { return table().tops; }

const STileTop& s_tile_top_for(bool single_precision) {
  return table().for_precision(single_precision, "S-tile");
}

std::vector<STileCallPlan> plan_s_tile_calls(const STileTop& top, const STileLayout& L) {
  const int num_pairs = static_cast<int>(L.pair_cam.size() / 2);
  const int nnz = L.m > 0 ? L.cam_ptr[static_cast<std::size_t>(L.m)] : 0;
  std::vector<STileCallPlan> plan;
  std::vector<int> w_local(static_cast<std::size_t>(nnz), -1);  // global observation -> local W block
  STileCallPlan call;
  int row_y_begin = 0;  // local y_begin of the current row
  auto flush = [&] {
    if (call.pairs.empty()) return;
    for (int o : call.w_obs) w_local[static_cast<std::size_t>(o)] = -1;
    call.local_cameras = static_cast<int>(call.row_camera.size()) + 1;  // + the id of every k != j
    plan.push_back(std::move(call));
    call = STileCallPlan();
  };
  for (int p = 0; p < num_pairs; ++p) {
    const int j = L.pair_cam[2 * static_cast<std::size_t>(p)], k = L.pair_cam[2 * static_cast<std::size_t>(p) + 1];
    const int t0 = L.pair_ptr[static_cast<std::size_t>(p)], t1 = L.pair_ptr[static_cast<std::size_t>(p) + 1];
    const int y_begin = L.cam_ptr[static_cast<std::size_t>(j)], y_count = L.cam_ptr[static_cast<std::size_t>(j) + 1] - y_begin;
    if (y_count > top.max_row_obs)
      fail_no_call_holds(top.name, "camera " + std::to_string(j) + " has " + std::to_string(y_count) +
                                   " observations, more than its row buffer's " + std::to_string(top.max_row_obs));
    if (t1 - t0 > top.max_row_obs)
      fail_no_call_holds(top.name, "cameras " + std::to_string(j) + " and " + std::to_string(k) + " share " +
                                   std::to_string(t1 - t0) + " points, more than " + std::to_string(top.max_row_obs));
    // What this pair adds to the current call, and whether it still fits.
    const bool new_row = call.row_camera.empty() || call.row_camera.back() != j;
    int new_w = 0;
    for (int t = t0; t < t1; ++t)
      if (w_local[static_cast<std::size_t>(L.term_w[static_cast<std::size_t>(t)])] < 0) ++new_w;
    const bool fits = static_cast<int>(call.row_camera.size()) + (new_row ? 1 : 0) <= top.max_cameras - 1 &&
                      static_cast<int>(call.pairs.size()) + 1 <= top.max_pairs &&
                      static_cast<int>(call.terms.size()) + (t1 - t0) <= top.max_terms &&
                      static_cast<int>(call.y_obs.size()) + (new_row ? y_count : 0) <= top.max_obs &&
                      static_cast<int>(call.w_obs.size()) + new_w <= top.max_obs;
    if (!fits) flush();  // one pair alone always fits: its rows and terms are within MaxRowObs <= MaxObs
    if (call.pairs.empty()) call.first_pair = p;
    if (call.row_camera.empty() || call.row_camera.back() != j) {
      call.row_camera.push_back(j);
      row_y_begin = static_cast<int>(call.y_obs.size());
      for (int o = y_begin; o < y_begin + y_count; ++o) call.y_obs.push_back(o);
    }
    const int j_local = static_cast<int>(call.row_camera.size()) - 1;
    sba::STilePair rec{};
    rec.j = j_local;
    rec.k = k == j ? j_local : -1;  // off-diagonal: set to the call's extra id when the call is complete
    rec.term_begin = static_cast<int>(call.terms.size());
    rec.term_end = rec.term_begin + (t1 - t0);
    rec.y_begin = row_y_begin;
    rec.y_count = y_count;
    for (int t = t0; t < t1; ++t) {
      const int wo = L.term_w[static_cast<std::size_t>(t)];
      int& local = w_local[static_cast<std::size_t>(wo)];
      if (local < 0) {
        local = static_cast<int>(call.w_obs.size());
        call.w_obs.push_back(wo);
      }
      call.terms.push_back(sba::STileTerm{L.term_y[static_cast<std::size_t>(t)] - y_begin, local});
    }
    call.pairs.push_back(rec);
  }
  flush();
  for (STileCallPlan& c : plan)
    for (sba::STilePair& rec : c.pairs)
      if (rec.k < 0) rec.k = c.local_cameras - 1;
  return plan;
}

template <class T>
STileDevice<T>::STileDevice(const DeviceOptions& options, const STileLayout& layout)
    : options_(options), top_(s_tile_top_for(sizeof(T) == 4)), plan_(plan_s_tile_calls(top_, layout)) {
  constexpr int kBlock = sba::STileWords<T>::kBlock, kTile = sba::STileWords<T>::kTile;
  ustar_.resize(static_cast<std::size_t>(top_.max_cameras) * kTile);
  y_.resize(static_cast<std::size_t>(top_.max_obs) * kBlock);
  w_.resize(static_cast<std::size_t>(top_.max_obs) * kBlock);
  s_.resize(static_cast<std::size_t>(top_.max_pairs) * kTile);
  pairs_.resize(static_cast<std::size_t>(top_.max_pairs));
  terms_.resize(static_cast<std::size_t>(top_.max_terms));
  for (const STileCallPlan& c : plan_) {
    const long word = sizeof(AxiWord512<T>);
    bytes_.to_device += static_cast<long>(c.pairs.size() * sizeof(sba::STilePair) + c.terms.size() * sizeof(sba::STileTerm)) +
                        word * (static_cast<long>(c.row_camera.size()) * kTile +
                                static_cast<long>(c.y_obs.size() + c.w_obs.size()) * kBlock);
    bytes_.from_device += word * static_cast<long>(c.pairs.size()) * kTile;
  }
}

template <class T>
void STileDevice<T>::run(const T* ustar, const T* y, const T* w, T* s) {
  constexpr int kBlock = sba::STileWords<T>::kBlock, kTile = sba::STileWords<T>::kTile;
  for (std::size_t c = 0; c < plan_.size(); ++c) {
    const STileCallPlan& call = plan_[c];
    const int rows = static_cast<int>(call.row_camera.size());
    for (int r = 0; r < rows; ++r)
      sba::pack_blocks<T, sba::kUBlock, 1>(1, ustar + sba::kUBlock * static_cast<long>(call.row_camera[r]),
                                           &ustar_[static_cast<std::size_t>(kTile) * r]);
    for (std::size_t b = 0; b < call.y_obs.size(); ++b)
      sba::pack_blocks<T, sba::kWBlock, 1>(1, y + sba::kWBlock * static_cast<long>(call.y_obs[b]), &y_[kBlock * b]);
    for (std::size_t b = 0; b < call.w_obs.size(); ++b)
      sba::pack_blocks<T, sba::kWBlock, 1>(1, w + sba::kWBlock * static_cast<long>(call.w_obs[b]), &w_[kBlock * b]);
    std::copy(call.pairs.begin(), call.pairs.end(), pairs_.begin());
    std::copy(call.terms.begin(), call.terms.end(), terms_.begin());
    int m = call.local_cameras, num_pairs = static_cast<int>(call.pairs.size());
    const std::size_t word = sizeof(AxiWord512<T>);
    using K = TopArg::Kind;
    TopCall tc{top_.name,
               {{K::kScalar, "m", &m, sizeof m},
                {K::kScalar, "num_pairs", &num_pairs, sizeof num_pairs},
                {K::kIn, "pairs", pairs_.data(), call.pairs.size() * sizeof(sba::STilePair)},
                {K::kIn, "terms", terms_.data(), call.terms.size() * sizeof(sba::STileTerm)},
                {K::kIn, "ustar", ustar_.data(), word * kTile * static_cast<std::size_t>(rows)},
                {K::kIn, "y", y_.data(), word * kBlock * call.y_obs.size()},
                {K::kIn, "w", w_.data(), word * kBlock * call.w_obs.size()},
                {K::kOut, "s", s_.data(), word * kTile * call.pairs.size()}},
               0};
    run_top_call(options_, tc, [&] {
      return table().csim_entry<T>(top_.name, "S-tile")(
          m, num_pairs, pairs_.data(), terms_.data(), ustar_.data(), y_.data(), w_.data(), s_.data());
    });
    require_ok_status(tc, c, static_cast<int>(plan_.size()));
    sba::unpack_blocks<T, sba::kUBlock, 1>(static_cast<long>(call.pairs.size()), s_.data(),
                                           s + sba::kUBlock * static_cast<long>(call.first_pair));
  }
}

template class STileDevice<float>;
template class STileDevice<double>;

}  // namespace lmhls::device
