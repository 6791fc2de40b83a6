#include "steadyhand/engine/params_file.hpp"

#include "steadyhand/base/errors.hpp"

#include <toml++/toml.h>

#include <fstream>
#include <sstream>

namespace sh {

namespace {
std::string where(const std::string& name, const toml::source_region& r) {
  return name + ":" + std::to_string(r.begin.line);
}
}  // namespace

DfcParams parse_dfc_params(const std::string& text, const std::string& name, DfcParams p) {
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw InputError(name + ":" + std::to_string(e.source().begin.line) + ": " + std::string(e.description()));
  }
  std::size_t n = 0;
  const DfcParamField* fields = dfc_param_fields(&n);
  for (auto&& [key, node] : root) {
    if (key.str() != "constraint")
      throw InputError(where(name, node.source()) + ": unknown table '" + std::string(key.str()) +
                       "' (expected [constraint])");
    const toml::table* t = node.as_table();
    if (!t) throw InputError(where(name, node.source()) + ": 'constraint' must be a table");
    for (auto&& [k, v] : *t) {
      const DfcParamField* f = nullptr;
      for (std::size_t i = 0; i < n; ++i)
        if (fields[i].key == k.str()) f = &fields[i];
      if (!f) {
        std::string known;
        for (std::size_t i = 0; i < n; ++i) known += (i ? ", " : "") + std::string(fields[i].key);
        throw InputError(where(name, v.source()) + ": unknown key constraint." + std::string(k.str()) +
                         " (known: " + known + ")");
      }
      const std::optional<double> d = v.value<double>();
      if (!d || !(v.is_floating_point() || v.is_integer()))
        throw InputError(where(name, v.source()) + ": constraint." + std::string(k.str()) + " must be a number (" +
                         std::string(f->unit) + ")");
      DfcParams trial = p;
      trial.*(f->member) = *d;
      if (std::string e = validation_error(trial); !e.empty()) throw InputError(where(name, v.source()) + ": " + e);
      p = trial;
    }
  }
  return p;
}

DfcParams load_dfc_params(const std::string& path, DfcParams base) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the parameters file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_dfc_params(ss.str(), path, base);
}

}  // namespace sh
