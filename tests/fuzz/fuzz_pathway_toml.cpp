// libFuzzer target: the pathway TOML (engine/pathway_spec). An accepted file is within the
// documented limits (points, segments) that the recording reader also enforces.
#include "fuzz_text.hpp"
#include "steadyhand/engine/pathway_spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sh::fuzz::parse_text(data, size, [](const std::string& t) {
    const sh::PathwaySpec s = sh::parse_pathway_spec(t, "fuzz");
    if (s.points.size() < 4 || s.points.size() > 1000) std::abort();
  });
}
