#include "steadyhand/engine/tick_record.hpp"

namespace sh {

TickRecord make_tick_record(const TickInput& in, const TickOutput& out) noexcept {
  TickRecord r;
  r.tick = out.tick;
  r.input = in;
  r.state_hash = out.state_hash;
  r.tool_p = out.tool.p;
  r.wrench = out.wrench;
  r.separation_mm = out.contact.separation;
  r.phase = out.phase;
  return r;
}

}  // namespace sh
