#include "host/device/pcg_top.hpp"

#include <string>

#include "hls/sba/pcg_solve_packed.hpp"
#include "hls/sba/s_tile_engine.hpp"
#include "host/device/run_top.hpp"
#include "host/device/shipped_tops.hpp"  // generated from hls/tops/shipped_tops.txt
#include "host/device/top_table.hpp"

namespace lmhls::device {
namespace {

// The signature every PCG top shares (hls/tops/templates/sba_pcg.hpp.in), its arrays as pointers.
template <class T>
using PcgTopFunction = int (*)(int, int, const int*, const int*, const AxiWord512<T>*, const AxiWord512<T>*, T, int, T,
                               AxiWord512<T>*, AxiWord512<T>*, double*);

using PcgTops = TopTable<PcgTop, PcgTopFunction>;

const PcgTops& pcg_table() {
  static const PcgTops t = [] {
    PcgTops out;
#define LMHLS_ADD_PCG_TOP(name, scalar, parts)                                                                     \
  out.add(PcgTop{#name, sizeof(scalar) == 4, tops::name##_config::kMaxCameras, tops::name##_config::kMaxPairs, \
                 tops::name##_config::kMaxIterations},                                                            \
          &name, parts);
    LMHLS_SHIPPED_PCG_TOPS(LMHLS_ADD_PCG_TOP)
#undef LMHLS_ADD_PCG_TOP
    return out;
  }();
  return t;
}

}  // namespace

const std::vector<PcgTop>& shipped_pcg_tops() { return pcg_table().tops; }

const PcgTop* pcg_top_or_null(bool single_precision, Part part) { return pcg_table().find(single_precision, part); }

template <class T>
PcgDevice<T>::PcgDevice(const DeviceOptions& options, int m, const std::vector<int>& pair_cam,
                        const std::vector<int>& diag_pair)
    : options_(options), top_(pcg_table().for_part(sizeof(T) == 4, options.part, "PCG")), m_(m), pair_cam_(pair_cam),
      diag_pair_(diag_pair) {
  typedef sba::PcgWords<T> Wd;
  const long pairs = static_cast<long>(pair_cam.size() / 2);
  if (m > top_.max_cameras)
    fail_no_call_holds(top_.name, "the problem has " + std::to_string(m) + " cameras, more than the " +
                                      std::to_string(top_.max_cameras) + " whose CG vectors the top keeps on chip");
  if (pairs > top_.max_pairs)
    fail_no_call_holds(top_.name, "the problem has " + std::to_string(pairs) + " S tiles, more than the " +
                                      std::to_string(top_.max_pairs) + " its tile port addresses");
  s_.resize(static_cast<std::size_t>(pairs) * Wd::kTile);
  e_.resize(static_cast<std::size_t>(m) * Wd::kCamera);
  x_.resize(e_.size());
  minv_ = ResidentArray<AxiWord512<T>>(options, static_cast<std::size_t>(m) * Wd::kTile, HostCopy::kNone,
                                       Placement::kBoard);
  const long word = sizeof(AxiWord512<T>);
  bytes_.to_device = 4 * (2 * pairs + m) + word * (pairs * Wd::kTile + m * Wd::kCamera);
  bytes_.from_device = word * m * Wd::kCamera + 8 * Wd::kReport;
}

template <class T>
sba::SbaStatus PcgDevice<T>::run(const T* S, const T* e, T tolerance, int max_iterations, T model_tolerance, T* delta_a,
                                 sba::PcgReport<T>* report) {
  typedef sba::PcgWords<T> Wd;
  moved_ = TransferBytes{};
  if (max_iterations > top_.max_iterations)
    fail_no_call_holds(top_.name, std::to_string(max_iterations) + " CG iterations, more than its " +
                                      std::to_string(top_.max_iterations));
  int m = m_, pairs = static_cast<int>(pair_cam_.size() / 2);
  sba::pack_blocks<T, sba::kUBlock, 1>(pairs, S, s_.data());
  sba::pack_blocks<T, sba::kCnp, 1>(m, e, e_.data());
  double words[Wd::kReport] = {0, 0, 0};
  using K = TopArg::Kind;
  const std::size_t word = sizeof(AxiWord512<T>);
  TopCall tc{top_.name,
             {{K::kScalar, "m", &m, sizeof m},
              {K::kScalar, "num_pairs", &pairs, sizeof pairs},
              {K::kIn, "pair_cam", pair_cam_.data(), sizeof(int) * pair_cam_.size()},
              {K::kIn, "diag_pair", diag_pair_.data(), sizeof(int) * diag_pair_.size()},
              {K::kIn, "s", s_.data(), word * s_.size()},
              {K::kIn, "e", e_.data(), word * e_.size()},
              {K::kScalar, "tolerance", &tolerance, sizeof tolerance},
              {K::kScalar, "max_iterations", &max_iterations, sizeof max_iterations},
              {K::kScalar, "model_tolerance", &model_tolerance, sizeof model_tolerance},
              minv_.written("minv", 0, minv_.size()),
              {K::kOut, "x", x_.data(), word * x_.size()},
              {K::kOut, "report", words, sizeof words}},
             0};
  run_top_call(options_, tc, [&] {
    return pcg_table().csim_entry<T>(top_.name, "PCG")(m, pairs, pair_cam_.data(), diag_pair_.data(), s_.data(),
                                                       e_.data(), tolerance, max_iterations, model_tolerance,
                                                       minv_.host(), x_.data(), words);
  });
  moved_ += transfer_bytes(tc);
  const sba::SbaStatus st = static_cast<sba::SbaStatus>(tc.status);
  if (st != sba::SbaStatus::kOk && st != sba::SbaStatus::kSingular && st != sba::SbaStatus::kNonFinite)
    require_ok_status(tc, 0, 1);
  sba::unpack_blocks<T, sba::kCnp, 1>(m, x_.data(), delta_a);
  report->iterations = static_cast<int>(words[0]);
  report->relative_residual = static_cast<T>(words[1]);
  report->converged = words[2] != 0.0;
  return st;
}

template class PcgDevice<float>;
template class PcgDevice<double>;

}  // namespace lmhls::device
