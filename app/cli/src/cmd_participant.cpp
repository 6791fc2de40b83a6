// `steadyhand participant`: one headless session with a scripted participant.
#include "steadyhand/base/number_format.hpp"
#include "steadyhand/cli/commands.hpp"
#include "steadyhand/cli/run_json.hpp"
#include "steadyhand/devices/participant_run.hpp"
#include "steadyhand/engine/headless_run.hpp"

#include <cstdio>

namespace sh {

void ParticipantArgs::add_options(CLI::App& c) {
  add_session_options(c, session);
  c.add_option("--participant,-i", participant, "Index of the participant in the default population")
      ->capture_default_str();
  c.add_flag("--json", json, "Print one JSON object (the same keys as `steadyhand run --json`)");
}

int run(const ParticipantArgs& a) {
  RunOptions r;
  r.session = a.session.build();
  r.session.input = InputKind::HandTarget;
  const ParticipantPopulation population;
  const ParticipantParams params = population.sample(r.session.seed, a.participant);
  const ParticipantRunResult p = run_participant(r.session, params, participant_seed(r.session.seed, a.participant));
  const RunResult res{p.ticks, p.phase, p.metrics, p.final_state_hash};
  r.duration_s = static_cast<double>(p.ticks) * r.session.params.dt;
  if (a.json) {
    std::printf("%s\n", run_result_json(r, res).c_str());
    return 0;
  }
  const Metrics& m = res.metrics;
  std::printf("participant %llu: pathway '%s', %s, seed %llu: %llu ticks, %s",
              static_cast<unsigned long long>(a.participant), r.session.pathway.name.c_str(),
              std::string(method_name(r.session.method)).c_str(), static_cast<unsigned long long>(r.session.seed),
              static_cast<unsigned long long>(res.ticks), phase_name(res.phase));
  if (m.completion_s >= 0) std::printf(" in %.3f s", m.completion_s);
  std::printf("\n");
  std::printf("participant: mean separation %.3f mm, contact %.1f %%, mean power %.3f mW, absorbed %.3f mJ\n",
              m.mean_separation_mm(), m.contact_percent(), m.mean_power_mW(), m.energy_absorbed_mJ);
  std::printf("participant: final state hash %s\n", hex64(res.final_state_hash).c_str());
  return 0;
}

}  // namespace sh
