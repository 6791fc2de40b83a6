// libFuzzer target: the simulated participants' population TOML (devices/participant_population).
// An accepted population can be written back and parsed again to the same ranges.
#include "fuzz_text.hpp"
#include "steadyhand/devices/participant/population.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sh::fuzz::parse_text(data, size, [](const std::string& t) {
    const sh::ParticipantPopulation p = sh::parse_participant_population(t, "fuzz");
    const sh::ParticipantPopulation back = sh::parse_participant_population(sh::participant_population_toml(p), "fuzz");
    for (std::size_t i = 0; i < p.range.size(); ++i)
      if (back.range[i].lo != p.range[i].lo || back.range[i].hi != p.range[i].hi) std::abort();
  });
}
