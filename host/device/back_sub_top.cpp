#include "host/device/back_sub_top.hpp"

#include <algorithm>
#include <string>

#include "hls/sba/s_tile_engine.hpp"
#include "host/device/shipped_tops.hpp"  // generated from hls/tops/shipped_tops.txt
#include "host/device/point_runs.hpp"
#include "host/device/run_top.hpp"
#include "host/device/top_table.hpp"

namespace lmhls::device {
namespace {

// The signature every back-substitution top shares (hls/tops/templates/sba_backsub.hpp.in), its arrays as
// pointers.
template <class T>
using BackSubTopFunction = int (*)(int, int, const int*, const sba::BackSubTerm*, const AxiWord512<T>*,
                                   const AxiWord512<T>*, const AxiWord512<T>*, AxiWord512<T>*);

using BackSubTops = TopTable<BackSubTop, BackSubTopFunction>;

const BackSubTops& back_sub_table() {
  static const BackSubTops t = [] {
    BackSubTops out;
#define LMHLS_ADD_BACKSUB_TOP(name, scalar, parts)                                                                 \
  out.add(BackSubTop{#name, sizeof(scalar) == 4, tops::name##_config::kMaxPoints, tops::name##_config::kMaxTerms, \
                     tops::name##_config::kMaxObs, tops::name##_config::kMaxCameras},                        \
          &name, parts);
    LMHLS_SHIPPED_BACKSUB_TOPS(LMHLS_ADD_BACKSUB_TOP)
#undef LMHLS_ADD_BACKSUB_TOP
    return out;
  }();
  return t;
}

}  // namespace

const std::vector<BackSubTop>& shipped_back_sub_tops() { return back_sub_table().tops; }

const BackSubTop& back_sub_top_for(bool single_precision, Part part) {
  return back_sub_table().for_part(single_precision, part, "back-substitution");
}

std::vector<BackSubCallPlan> plan_back_sub_calls(const BackSubTop& top, const BackSubLayout& L) {
  if (L.m > top.max_cameras)
    fail_no_call_holds(top.name, "the problem has " + std::to_string(L.m) + " cameras, more than the " +
                                     std::to_string(top.max_cameras) + " its delta_a port holds");
  const int terms_limit = std::min(top.max_terms, top.max_obs);  // a call's W blocks are its terms
  const int lanes = top.single_precision
                        ? sba::back_sub_lanes<float, Kintex7Fpu200<float>>()
                        : sba::back_sub_lanes<double, Kintex7Fpu200<double>>();
  std::vector<BackSubCallPlan> plan;
  for (PointRunCall& run : plan_point_runs(top.name, top.max_points, terms_limit, lanes,
                                           PointRunLayout{L.n, L.point_ptr, L.point_obs})) {
    BackSubCallPlan call;
    call.first_point = run.first_point;
    call.counts = std::move(run.counts);
    call.terms.resize(run.obs.size());
    for (std::size_t t = 0; t < run.obs.size(); ++t)
      call.terms[t] = sba::BackSubTerm{static_cast<int>(t), L.obs_camera[static_cast<std::size_t>(run.obs[t])]};
    call.w_obs = std::move(run.obs);
    plan.push_back(std::move(call));
  }
  return plan;
}

template <class T>
BackSubDevice<T>::BackSubDevice(const DeviceOptions& options, const BackSubLayout& layout)
    : options_(options), top_(back_sub_top_for(sizeof(T) == 4, options.part)), m_(layout.m),
      plan_(plan_back_sub_calls(top_, layout)) {
  typedef sba::BackSubWords<T> Wd;
  const std::size_t calls_points = largest_call(plan_, [](const BackSubCallPlan& c) { return c.counts.size(); });
  const std::size_t calls_terms = largest_call(plan_, [](const BackSubCallPlan& c) { return c.terms.size(); });
  const std::size_t calls_w = largest_call(plan_, [](const BackSubCallPlan& c) { return c.w_obs.size(); });
  counts_.resize(calls_points);
  terms_.resize(calls_terms);
  point_words_.resize(calls_points * Wd::kPoint);
  w_.resize(calls_w * Wd::kBlock);
  delta_a_.resize(static_cast<std::size_t>(m_) * Wd::kCamera);  // every call's delta_a is the whole problem's
  delta_b_.resize(calls_points);
  const long word = sizeof(AxiWord512<T>);
  for (const BackSubCallPlan& c : plan_) {
    const long np = static_cast<long>(c.counts.size()), nt = static_cast<long>(c.terms.size());
    bytes_.to_device += 4 * np + static_cast<long>(sizeof(sba::BackSubTerm)) * nt +
                        word * (np * Wd::kPoint + nt * Wd::kBlock + static_cast<long>(m_) * Wd::kCamera);
    bytes_.from_device += word * np;
  }
}

template <class T>
void BackSubDevice<T>::run(const T* w, const T* vinv, const T* eps_b, const T* delta_a, T* delta_b) {
  moved_ = TransferBytes{};
  typedef sba::BackSubWords<T> Wd;
  sba::pack_blocks<T, sba::kCnp, 1>(m_, delta_a, delta_a_.data());
  for (std::size_t c = 0; c < plan_.size(); ++c) {
    const BackSubCallPlan& call = plan_[c];
    int n = static_cast<int>(call.counts.size()), m = m_;
    for (int i = 0; i < n; ++i) {
      const long g = call.first_point + i;
      T pin[sba::kVBlock + sba::kPnp];
      std::copy(vinv + sba::kVBlock * g, vinv + sba::kVBlock * (g + 1), pin);
      std::copy(eps_b + sba::kPnp * g, eps_b + sba::kPnp * (g + 1), pin + sba::kVBlock);
      sba::pack_blocks<T, sba::kVBlock + sba::kPnp, 1>(1, pin, &point_words_[static_cast<std::size_t>(Wd::kPoint) * i]);
    }
    for (std::size_t b = 0; b < call.w_obs.size(); ++b)
      sba::pack_blocks<T, sba::kWBlock, 1>(1, w + sba::kWBlock * static_cast<long>(call.w_obs[b]), &w_[Wd::kBlock * b]);
    std::copy(call.counts.begin(), call.counts.end(), counts_.begin());
    std::copy(call.terms.begin(), call.terms.end(), terms_.begin());
    const std::size_t word = sizeof(AxiWord512<T>);
    using K = TopArg::Kind;
    TopCall tc{top_.name,
               {{K::kScalar, "n", &n, sizeof n},
                {K::kScalar, "m", &m, sizeof m},
                {K::kIn, "term_count", counts_.data(), call.counts.size() * sizeof(int)},
                {K::kIn, "terms", terms_.data(), call.terms.size() * sizeof(sba::BackSubTerm)},
                {K::kIn, "point_words", point_words_.data(), word * Wd::kPoint * call.counts.size()},
                {K::kIn, "w", w_.data(), word * Wd::kBlock * call.w_obs.size()},
                {K::kIn, "delta_a", delta_a_.data(), word * Wd::kCamera * static_cast<std::size_t>(m_)},
                {K::kOut, "delta_b", delta_b_.data(), word * call.counts.size()}},
               0};
    run_top_call(options_, tc, [&] {
      return back_sub_table().csim_entry<T>(top_.name, "back-substitution")(
          n, m, counts_.data(), terms_.data(), point_words_.data(), w_.data(), delta_a_.data(), delta_b_.data());
    });
    moved_ += transfer_bytes(tc);
    require_ok_status(tc, c, static_cast<int>(plan_.size()));
    sba::unpack_blocks<T, sba::kPnp, 1>(n, delta_b_.data(), delta_b + sba::kPnp * static_cast<long>(call.first_point));
  }
}

template class BackSubDevice<float>;
template class BackSubDevice<double>;

}  // namespace lmhls::device
