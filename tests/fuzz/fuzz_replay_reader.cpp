// libFuzzer entry: any bytes through the replay reader must give a header error (InputError) or a
// valid prefix, without a crash, a sanitizer report, a hang or an unbounded allocation.
#include "steadyhand/base/errors.hpp"
#include "steadyhand/replays/reader.hpp"

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    sh::ReplayReader r(bytes, "fuzz");
    sh::DecodedChunk d;
    std::uint64_t ticks = 0;
    while (r.next(d)) {
      ticks += d.inputs.size();
      if (d.inputs.empty() || d.keyframes.empty()) std::abort();  // a chunk always holds both
    }
    if (ticks != r.tail().ticks || r.tail().valid_end > size) std::abort();
    if (!r.complete() && r.tail_message().empty()) std::abort();
  } catch (const sh::InputError&) {
  }
  return 0;
}
