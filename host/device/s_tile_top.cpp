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
using STileTopFunction = int (*)(int, int, T, int, T, T, const sba::STilePair*, const sba::STileTerm*,
                                 const AxiWord512<T>*, const AxiWord512<T>*, const AxiWord512<T>*, AxiWord512<T>*);

using STileTops = TopTable<STileTop, STileTopFunction>;

const STileTops& s_tile_table() {
  static const STileTops t = [] {
    STileTops out;
#define LMHLS_ADD_SBA_TOP(name, scalar, parts)                                                                     \
  out.add(STileTop{#name, sizeof(scalar) == 4, tops::name##_config::kMaxCameras, tops::name##_config::kMaxObs, \
                   tops::name##_config::kMaxPairs, tops::name##_config::kMaxTerms,                           \
                   tops::name##_config::kMaxRowObs, tops::name##_config::kTermII},                           \
          &name, parts);
    LMHLS_SHIPPED_SBA_TOPS(LMHLS_ADD_SBA_TOP)
#undef LMHLS_ADD_SBA_TOP
    return out;
  }();
  return t;
}

}  // namespace

const std::vector<STileTop>& shipped_s_tile_tops() { return s_tile_table().tops; }

const STileTop& s_tile_top_for(bool single_precision, Part part) {
  return s_tile_table().for_part(single_precision, part, "S-tile");
}

namespace {

// The plan; without `keep_blocks` each call keeps its records and W blocks but not its terms and Y blocks
// (only their counts), which is all a cost model needs and a fraction of the memory.
std::vector<STileCallPlan> plan_calls(const STileTop& top, const STileLayout& L, bool keep_blocks) {
  const int num_pairs = static_cast<int>(L.pair_cam.size() / 2);
  const int nnz = L.m > 0 ? L.cam_ptr[static_cast<std::size_t>(L.m)] : 0;
  const int R = top.max_row_obs;
  std::vector<STileCallPlan> plan;
  std::vector<int> w_local(static_cast<std::size_t>(nnz), -1);  // global observation -> local W block
  STileCallPlan call;
  int row_j = -1, row_c = -1;    // camera and chunk of the current local row
  int row_y_begin = 0;           // local y_begin of the current row
  int call_terms = 0, call_y = 0;  // the call's terms and Y blocks so far
  auto flush = [&] {
    if (call.pairs.empty()) return;
    for (int o : call.w_obs) w_local[static_cast<std::size_t>(o)] = -1;
    call.local_cameras = static_cast<int>(call.row_u.size()) + 1;  // + the id of every k != j
    plan.push_back(std::move(call));
    call = STileCallPlan();
    row_j = row_c = -1;
    call_terms = call_y = 0;
  };
  // One record: the terms `terms` of pair p (row camera j, column k) whose Y blocks lie in chunk c of
  // camera j's observations (R of them at most).
  std::vector<int> terms;
  auto add = [&](int p, int j, int k, int c) {
    const int cy0 = L.cam_ptr[static_cast<std::size_t>(j)] + c * R;
    const int cy_count = std::min(R, L.cam_ptr[static_cast<std::size_t>(j) + 1] - cy0);
    const bool new_row = row_j != j || row_c != c;
    int new_w = 0;
    for (int t : terms)
      if (w_local[static_cast<std::size_t>(L.term_w[static_cast<std::size_t>(t)])] < 0) ++new_w;
    const int nt = static_cast<int>(terms.size());
    const bool fits = static_cast<int>(call.row_u.size()) + (new_row ? 1 : 0) <= top.max_cameras - 1 &&
                      static_cast<int>(call.pairs.size()) + 1 <= top.max_pairs &&
                      call_terms + nt <= top.max_terms && call_y + (new_row ? cy_count : 0) <= top.max_obs &&
                      static_cast<int>(call.w_obs.size()) + new_w <= top.max_obs;
    if (!fits) flush();  // one record alone always fits: its row chunk and its terms within R <= MaxObs
    if (row_j != j || row_c != c) {
      call.row_u.push_back(c == 0 ? j : -1);
      row_j = j;
      row_c = c;
      row_y_begin = call_y;
      call_y += cy_count;
      if (keep_blocks)
        for (int o = cy0; o < cy0 + cy_count; ++o) call.y_obs.push_back(o);
    }
    const int j_local = static_cast<int>(call.row_u.size()) - 1;
    sba::STilePair rec{};
    rec.j = j_local;
    rec.k = k == j ? j_local : -1;  // off-diagonal: set to the call's extra id when the call is complete
    rec.term_begin = call_terms;
    rec.term_end = rec.term_begin + nt;
    call_terms += nt;
    rec.y_begin = row_y_begin;
    rec.y_count = cy_count;
    rec.damp_u = c == 0 ? 1 : 0;  // the first chunk carries U_j, a later one a zero tile
    for (int t : terms) {
      const int wo = L.term_w[static_cast<std::size_t>(t)];
      int& local = w_local[static_cast<std::size_t>(wo)];
      if (local < 0) {
        local = static_cast<int>(call.w_obs.size());
        call.w_obs.push_back(wo);
      }
      if (keep_blocks) call.terms.push_back(sba::STileTerm{L.term_y[static_cast<std::size_t>(t)] - cy0, local});
    }
    call.pairs.push_back(rec);
    call.pair_of.push_back(p);
  };
  // Row by row (a row: the consecutive pairs of one camera j), chunk by chunk of j's observations, so
  // that a chunk's Y blocks are loaded once for all its pairs.
  for (int p0 = 0; p0 < num_pairs;) {
    const int j = L.pair_cam[2 * static_cast<std::size_t>(p0)];
    int p1 = p0;
    while (p1 < num_pairs && L.pair_cam[2 * static_cast<std::size_t>(p1)] == j) ++p1;
    const int n_j = L.cam_ptr[static_cast<std::size_t>(j) + 1] - L.cam_ptr[static_cast<std::size_t>(j)];
    const int chunks = std::max(1, (n_j + R - 1) / R);
    for (int c = 0; c < chunks; ++c) {
      const int lo = L.cam_ptr[static_cast<std::size_t>(j)] + c * R, hi = lo + R;
      for (int p = p0; p < p1; ++p) {
        terms.clear();
        for (int t = L.pair_ptr[static_cast<std::size_t>(p)]; t < L.pair_ptr[static_cast<std::size_t>(p) + 1]; ++t) {
          const int y = L.term_y[static_cast<std::size_t>(t)];
          if (y >= lo && y < hi) terms.push_back(t);
        }
        const bool no_terms = L.pair_ptr[static_cast<std::size_t>(p)] == L.pair_ptr[static_cast<std::size_t>(p) + 1];
        if (!terms.empty() || (c == 0 && no_terms))  // a pair of no terms: one record, its U* (diagonal) or 0
          add(p, j, L.pair_cam[2 * static_cast<std::size_t>(p) + 1], c);
      }
    }
    p0 = p1;
  }
  flush();
  for (STileCallPlan& c : plan)
    for (sba::STilePair& rec : c.pairs)
      if (rec.k < 0) rec.k = c.local_cameras - 1;
  return plan;
}

}  // namespace

std::vector<STileCallPlan> plan_s_tile_calls(const STileTop& top, const STileLayout& layout) {
  return plan_calls(top, layout, true);
}

std::vector<STileCallPlan> plan_s_tile_call_shapes(const STileTop& top, const STileLayout& layout) {
  return plan_calls(top, layout, false);
}

template <class T>
STileDevice<T>::STileDevice(const DeviceOptions& options, const STileLayout& layout)
    : options_(options), top_(s_tile_top_for(sizeof(T) == 4, options.part)), plan_(plan_s_tile_calls(top_, layout)),
      num_pairs_(static_cast<int>(layout.pair_cam.size() / 2)) {
  constexpr int kBlock = sba::STileWords<T>::kBlock, kTile = sba::STileWords<T>::kTile;
  u_.resize(largest_call(plan_, [](const STileCallPlan& c) { return c.row_u.size(); }) * kTile);
  y_.resize(largest_call(plan_, [](const STileCallPlan& c) { return c.y_obs.size(); }) * kBlock);
  w_.resize(largest_call(plan_, [](const STileCallPlan& c) { return c.w_obs.size(); }) * kBlock);
  const std::size_t calls_pairs = largest_call(plan_, [](const STileCallPlan& c) { return c.pairs.size(); });
  s_.resize(calls_pairs * kTile);
  pairs_.resize(calls_pairs);
  terms_.resize(largest_call(plan_, [](const STileCallPlan& c) { return c.terms.size(); }));
  for (const STileCallPlan& c : plan_) {
    const long word = sizeof(AxiWord512<T>);
    bytes_.to_device += static_cast<long>(c.pairs.size() * sizeof(sba::STilePair) + c.terms.size() * sizeof(sba::STileTerm)) +
                        word * (static_cast<long>(c.row_u.size()) * kTile +
                                static_cast<long>(c.y_obs.size() + c.w_obs.size()) * kBlock);
    bytes_.from_device += word * static_cast<long>(c.pairs.size()) * kTile;
  }
}

template <class T>
void STileDevice<T>::run(const T* u, const sba::Damping<T>& damping, const T* y, const T* w, T* s) {
  moved_ = TransferBytes{};
  constexpr int kBlock = sba::STileWords<T>::kBlock, kTile = sba::STileWords<T>::kTile;
  std::fill(s, s + sba::kUBlock * static_cast<long>(num_pairs_), T(0));  // the records' tiles add into it
  for (std::size_t c = 0; c < plan_.size(); ++c) {
    const STileCallPlan& call = plan_[c];
    const int rows = static_cast<int>(call.row_u.size());
    for (int r = 0; r < rows; ++r) {
      AxiWord512<T>* dst = &u_[static_cast<std::size_t>(kTile) * r];
      if (call.row_u[r] >= 0)
        sba::pack_blocks<T, sba::kUBlock, 1>(1, u + sba::kUBlock * static_cast<long>(call.row_u[r]), dst);
      else
        std::fill(dst, dst + kTile, AxiWord512<T>{});  // a later chunk of a row: its tiles carry no U (damp_u 0)
    }
    for (std::size_t b = 0; b < call.y_obs.size(); ++b)
      sba::pack_blocks<T, sba::kWBlock, 1>(1, y + sba::kWBlock * static_cast<long>(call.y_obs[b]), &y_[kBlock * b]);
    for (std::size_t b = 0; b < call.w_obs.size(); ++b)
      sba::pack_blocks<T, sba::kWBlock, 1>(1, w + sba::kWBlock * static_cast<long>(call.w_obs[b]), &w_[kBlock * b]);
    std::copy(call.pairs.begin(), call.pairs.end(), pairs_.begin());
    std::copy(call.terms.begin(), call.terms.end(), terms_.begin());
    int m = call.local_cameras, num_pairs = static_cast<int>(call.pairs.size());
    T mu = damping.mu, lo = damping.lo, hi = damping.hi;
    int mode = static_cast<int>(damping.mode);
    const std::size_t word = sizeof(AxiWord512<T>);
    using K = TopArg::Kind;
    TopCall tc{top_.name,
               {{K::kScalar, "m", &m, sizeof m},
                {K::kScalar, "num_pairs", &num_pairs, sizeof num_pairs},
                {K::kScalar, "mu", &mu, sizeof mu},
                {K::kScalar, "damping", &mode, sizeof mode},
                {K::kScalar, "lo", &lo, sizeof lo},
                {K::kScalar, "hi", &hi, sizeof hi},
                {K::kIn, "pairs", pairs_.data(), call.pairs.size() * sizeof(sba::STilePair)},
                {K::kIn, "terms", terms_.data(), call.terms.size() * sizeof(sba::STileTerm)},
                {K::kIn, "u", u_.data(), word * kTile * static_cast<std::size_t>(rows)},
                {K::kIn, "y", y_.data(), word * kBlock * call.y_obs.size()},
                {K::kIn, "w", w_.data(), word * kBlock * call.w_obs.size()},
                {K::kOut, "s", s_.data(), word * kTile * call.pairs.size()}},
               0};
    run_top_call(options_, tc, [&] {
      return s_tile_table().csim_entry<T>(top_.name, "S-tile")(
          m, num_pairs, mu, mode, lo, hi, pairs_.data(), terms_.data(), u_.data(), y_.data(), w_.data(), s_.data());
    });
    moved_ += transfer_bytes(tc);
    require_ok_status(tc, c, static_cast<int>(plan_.size()));
    T tile[sba::kUBlock];
    for (std::size_t q = 0; q < call.pairs.size(); ++q) {
      sba::unpack_blocks<T, sba::kUBlock, 1>(1, &s_[static_cast<std::size_t>(kTile) * q], tile);
      T* out = s + sba::kUBlock * static_cast<long>(call.pair_of[q]);
      for (int e = 0; e < sba::kUBlock; ++e) out[e] += tile[e];
    }
  }
}

template class STileDevice<float>;
template class STileDevice<double>;

}  // namespace lmhls::device
