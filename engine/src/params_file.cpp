#include "steadyhand/engine/params_file.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/base/file_io.hpp"
#include "steadyhand/base/toml_parse.hpp"

#include <toml++/toml.h>

namespace sh {

namespace {
// "NAME:LINE: problem" at the TOML node's line.
InputError at(const std::string& name, const toml::source_region& r, std::string problem) {
  return InputError::at_line(name, r.begin.line, std::move(problem));
}
}  // namespace

DfcParams parse_dfc_params(const std::string& text, const std::string& name, DfcParams p) {
  const toml::table root = parse_toml(text, name);
  // Table I's keys, then DFC6C's coupling keys: one list for lookup and for the message.
  std::size_t n_table = 0, n_coupling = 0;
  const DfcParamField* table = dfc_param_fields(&n_table);
  const DfcParamField* coupling = dfc_coupling_fields(&n_coupling);
  const std::size_t n = n_table + n_coupling;
  const auto field = [&](std::size_t i) -> const DfcParamField& {
    return i < n_table ? table[i] : coupling[i - n_table];
  };
  for (auto&& [key, node] : root) {
    if (key.str() != "constraint")
      throw at(name, node.source(), "unknown table '" + std::string(key.str()) + "' (expected [constraint])");
    const toml::table* t = node.as_table();
    if (!t) throw at(name, node.source(), "'constraint' must be a table");
    for (auto&& [k, v] : *t) {
      const DfcParamField* f = nullptr;
      for (std::size_t i = 0; i < n; ++i)
        if (field(i).key == k.str()) f = &field(i);
      if (!f) {
        std::string known;
        for (std::size_t i = 0; i < n; ++i) known += (i ? ", " : "") + std::string(field(i).key);
        throw at(name, v.source(), "unknown key constraint." + std::string(k.str()) + " (known: " + known + ")");
      }
      const std::optional<double> d = v.value<double>();
      if (!d || !(v.is_floating_point() || v.is_integer()))
        throw at(name, v.source(),
                 "constraint." + std::string(k.str()) + " must be a number (" + std::string(f->unit) + ")");
      DfcParams trial = p;
      trial.*(f->member) = *d;
      if (MaybeProblem e = validation_error(trial)) throw at(name, v.source(), e->message);
      p = trial;
    }
  }
  return p;
}

DfcParams load_dfc_params(const std::string& path, DfcParams base) {
  return parse_dfc_params(read_text_file(path, kMaxSettingsFileBytes, "the parameters file"), path, base);
}

}  // namespace sh
