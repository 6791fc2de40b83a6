// libFuzzer target: the game settings TOML (app/game/game_settings).
#include "fuzz_text.hpp"
#include "steadyhand/game/game_settings.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sh::fuzz::parse_text(data, size, [](const std::string& t) { (void)sh::parse_game_settings(t, "fuzz"); });
}
