// JSON and text reports of a refinement.
#include <Eigen/Dense>

#include <iomanip>
#include <sstream>

#include "hls/fpu/memory_model.hpp"
#include "host/rfm/refine.hpp"
#include "host/rfm/refine_settings.hpp"

namespace lmhls {

std::string objective_description(const RefineResult& r) {
  std::ostringstream out;
  out << "sum ";
  if (r.loss == RobustLoss::kNone)
    out << "f^2";
  else
    out << loss_name(r.loss) << " rho(f^2) at " << r.loss_scale_px << " px";
  out << " of the " << residual_name(r.residual) << " distance f";
  return out.str();
}

std::string device_summary(const HwModel& hw, int matches) {
  std::ostringstream out;
  out << "backend " << hw.backend << ", ";
  if (hw.top.empty()) {
    out << "no shipped top holds " << matches << " matches (the figures above are the kernel template's)";
  } else {
    out << "top " << hw.top << ": " << hw.to_device_bytes << " B to the board, " << hw.from_device_bytes
        << " B back, " << std::fixed << std::setprecision(3) << hw.transfer_ms << " ms over the link + "
        << hw.call_overhead_ms << " ms per call = " << hw.end_to_end_ms << " ms end to end";
  }
  if (!hw.fits_part)
    out << "; " << hw.dsp_estimate << " DSP do not fit the " << hw.part << "'s " << hw.part_dsp;
  return out.str();
}

nlohmann::json to_json(const RefineResult& r) {
  nlohmann::json j;
  std::vector<double> F(9);
  for (int k = 0; k < 9; ++k) F[static_cast<std::size_t>(k)] = r.F(k / 3, k % 3);
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(r.F).singularValues();
  j["F"] = F;
  j["rank2_ratio"] = sv(0) > 0 ? sv(2) / sv(0) : 0.0;  // sigma_3 / sigma_1 of the reported F
  j["status"] = r.status;
  j["matches"] = r.matches;
  j["rms_initial_px"] = r.rms_initial_px;
  j["rms_final_px"] = r.rms_final_px;
  j["objective"] = {{"what", "sum rho(f^2) over the refined matches, px^2"},
                    {"residual", residual_name(r.residual)},
                    {"loss", loss_name(r.loss)},
                    {"loss_scale_px", r.loss_scale_px},
                    {"initial", r.objective_initial},
                    {"final", r.objective_final}};
  j["iterations"] = {{"total", r.iterations}, {"case1", r.case1}, {"case2", r.case2}};
  j["precision"] = r.precision;
  j["arch"] = r.arch;
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& [name, cycles] : r.hw_model.per_stage) stages[name] = cycles;
  j["hw_model"] = {{"arch", r.hw_model.arch},           {"precision", r.hw_model.precision},
                   {"clock_mhz", r.hw_model.clock_mhz}, {"cycles", r.hw_model.cycles},
                   {"latency_ms", r.hw_model.latency_ms}, {"dsp_estimate", r.hw_model.dsp_estimate},
                   {"per_stage", stages},         {"backend", r.hw_model.backend},
                   {"part", r.hw_model.part},         {"fits_part", r.hw_model.fits_part}};
  nlohmann::json& hw = j["hw_model"];
  if (r.hw_model.top.empty()) {
    // No shipped top holds this many matches: the figures above are the kernel template's, not hardware's.
    hw["top"] = nullptr;
  } else {
    hw["top"] = r.hw_model.top;
    hw["transfer"] = {{"to_device_bytes", r.hw_model.to_device_bytes},
                      {"from_device_bytes", r.hw_model.from_device_bytes},
                      {"ms", r.hw_model.transfer_ms}};
    hw["call_overhead_ms"] = r.hw_model.call_overhead_ms;
    hw["end_to_end_ms"] = r.hw_model.end_to_end_ms;
  }
  return j;
}

}  // namespace lmhls
