// libFuzzer target: a participant session's manifest (app/study/session_manifest, JSON).
#include "fuzz_text.hpp"
#include "steadyhand/study/session_manifest.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sh::fuzz::parse_text(data, size, [](const std::string& t) { (void)sh::parse_manifest(t, "fuzz"); });
}
