// The `hw_model` block of `lmhls ba --json`: the modeled hardware cost of one iteration per step (compute,
// port and DRAM terms, hls/sba/sba_cycle_model.hpp), the S-tile engine and its KC705-fitting variant, the
// memory assumptions and the reduced-solve model. Shared by the CLI (ba_command.cpp) and the Python module,
// so both report the same fields.
#pragma once

#include <nlohmann/json.hpp>

#include "host/ba/bundle_adjuster.hpp"

namespace lmhls {
namespace ba {

nlohmann::json hw_model_json(const BaResult& r);

}  // namespace ba
}  // namespace lmhls
