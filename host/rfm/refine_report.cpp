// JSON and text reports of a refinement.
#include <Eigen/Dense>

#include <sstream>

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
                   {"per_stage", stages}};
  return j;
}

}  // namespace lmhls
