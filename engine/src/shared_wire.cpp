#include "steadyhand/engine/shared_wire.hpp"

#include "steadyhand/engine/session.hpp"

namespace sh {

SharedWire::SharedWire(const SessionConfig& config) : pathway_(session_pathway_spec(config)) {}

void SharedWire::step(double dt) noexcept {
  pathway_.step(dt);
  ++ticks_;
}

}  // namespace sh
