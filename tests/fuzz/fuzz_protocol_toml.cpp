// libFuzzer target: the experiment protocol TOML (app/study/protocol).
#include "fuzz_text.hpp"
#include "steadyhand/study/protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sh::fuzz::parse_text(data, size, [](const std::string& t) { (void)sh::parse_protocol(t, "fuzz"); });
}
