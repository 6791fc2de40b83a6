#include "steadyhand/cli/commands.hpp"

namespace sh {

void add_session_options(CLI::App* c, SessionOptions& o) {
  c->add_option("--pathway,-p", o.pathway, "Built-in pathway 1..6, or a pathway .toml file")->capture_default_str();
  c->add_option("--method,-m", o.method, "Constraint method: UC, DFC3T, DFC3R, FC6 or DFC6")->capture_default_str();
  c->add_option("--seed,-s", o.seed, "Session seed (the wire's walk and the input's randomness)")->capture_default_str();
  c->add_option("--theta", o.theta, "Apex angle of the redirection cone in rad, [0, pi/2] (default 0.4)");
  c->add_option("--params", o.params, "TOML parameters file with a [constraint] table (default: Table I)");
  c->add_option("--assets", o.assets, "Assets folder (default: $STEADYHAND_ASSETS or the source tree's assets/)");
}

}  // namespace sh
