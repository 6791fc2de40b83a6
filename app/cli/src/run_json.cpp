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
  for (const MetricField* f : run_json_metric_fields())
    visit_metric(*f, r.metrics, [&](auto v) {
      j[f->key] = f->negative_is_none && v < 0 ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(v);
    });
  j["final_state_hash"] = hex64(r.state_hash);
  return j.dump(2);
}

}  // namespace sh
