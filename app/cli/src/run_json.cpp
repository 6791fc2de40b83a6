#include "steadyhand/cli/run_json.hpp"

#include "steadyhand/base/number_format.hpp"

#include <nlohmann/json.hpp>

namespace sh {

std::string run_result_json(const RunOptions& opt, const RunResult& r) {
  nlohmann::ordered_json j;
  j["pathway"] = opt.session.pathway.name;
  j["method"] = std::string(method_name(opt.session.method));
  j["seed"] = opt.session.seed;
  j["ticks"] = r.ticks;
  j["phase"] = phase_name(r.phase);
  j["completed"] = r.phase == Phase::Completed;
  const Metrics& m = r.metrics;
  j["completion_s"] = m.completion_s >= 0 ? nlohmann::ordered_json(m.completion_s) : nlohmann::ordered_json(nullptr);
  j["traversal_ticks"] = m.traversal_ticks;
  j["mean_separation_mm"] = m.mean_separation_mm();
  j["contact_percent"] = m.contact_percent();
  j["mean_power_mW"] = m.mean_power_mW();
  j["energy_absorbed_mJ"] = m.energy_absorbed_mJ;
  j["path_length_mm"] = m.path_length_mm;
  j["peak_force_N"] = m.peak_force_N;
  j["peak_torque_Nmm"] = m.peak_torque_Nmm;
  j["fault_ticks"] = m.fault_ticks;
  j["final_state_hash"] = hex64(r.state_hash);
  return j.dump(2);
}

}  // namespace sh
