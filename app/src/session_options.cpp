#include "steadyhand/app/assets.hpp"
#include "steadyhand/app/commands.hpp"
#include "steadyhand/engine/errors.hpp"
#include "steadyhand/engine/params_file.hpp"
#include "steadyhand/engine/pathway_spec.hpp"

namespace sh {

Method method_option(const std::string& s) {
  if (const auto m = parse_method(s)) return *m;
  throw InputError("--method '" + s + "': unknown method (expected one of " + std::string(method_list()) + ")");
}

void SessionOptions::add_to(CLI::App* c) {
  c->add_option("--pathway,-p", pathway, "Built-in pathway 1..6, or a pathway .toml file")->capture_default_str();
  c->add_option("--method,-m", method, "Constraint method: UC, DFC3T, DFC3R, FC6 or DFC6")->capture_default_str();
  c->add_option("--seed,-s", seed, "Session seed (the wire's walk and the input's randomness)")->capture_default_str();
  c->add_option("--theta", theta, "Apex angle of the redirection cone in rad, [0, pi/2] (default 0.4)");
  c->add_option("--params", params, "TOML parameters file with a [constraint] table (default: Table I)");
  c->add_option("--assets", assets, "Assets folder (default: $STEADYHAND_ASSETS or the source tree's assets/)");
}

SessionConfig SessionOptions::build() const {
  SessionConfig c;
  c.method = method_option(method);
  c.seed = seed;
  c.params = params.empty() ? DfcParams{} : load_dfc_params(params);
  if (theta) {
    if (c.method == Method::FC6)
      throw InputError("--theta: FC6 is the frictional constraint with theta = 0 by definition; use DFC6 for another angle");
    c.params.theta = *theta;
    if (std::string e = validation_error(c.params); !e.empty()) throw InputError("--theta: " + e);
  }
  c.pathway = load_pathway_spec(resolve_pathway(pathway, assets_dir(assets)));
  return c;
}

}  // namespace sh
