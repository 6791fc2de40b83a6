// libFuzzer target: the constraint parameters TOML (engine/params_file). An accepted file gives
// parameters that pass their own validation.
#include "fuzz_text.hpp"
#include "steadyhand/engine/params_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sh::fuzz::parse_text(data, size, [](const std::string& t) {
    const sh::DfcParams p = sh::parse_dfc_params(t, "fuzz");
    if (!(p.dt > 0.0)) std::abort();
  });
}
