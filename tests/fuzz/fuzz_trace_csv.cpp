// libFuzzer target: `steadyhand trace`'s input CSV (app/cli/trace). Accepted rows hold finite
// poses with unit quaternions.
#include "fuzz_text.hpp"
#include "steadyhand/cli/trace.hpp"

#include <cmath>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sh::fuzz::parse_text(data, size, [](const std::string& t) {
    for (const sh::TraceRow& r : sh::parse_trace_csv(t, "fuzz"))
      for (const sh::Pose* p : {&r.tool, &r.target})
        if (!p->p.allFinite() || !(std::abs(p->q.norm() - 1.0) < 1e-9)) std::abort();
  });
}
