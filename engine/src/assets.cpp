#include "steadyhand/engine/assets.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/engine/pathway_spec.hpp"

#include <cstdlib>
#include <filesystem>

namespace sh {

std::string assets_dir(const std::string& explicit_dir) {
  std::string dir = explicit_dir;
  if (dir.empty())
    if (const char* env = std::getenv("STEADYHAND_ASSETS"); env && *env) dir = env;
  if (dir.empty()) dir = STEADYHAND_ASSETS_DIR;
  if (!std::filesystem::is_directory(std::filesystem::path(dir) / "pathways"))
    throw InputError(dir + ": not an assets folder (no pathways/ inside); set --assets or STEADYHAND_ASSETS");
  return dir;
}

std::string resolve_pathway(const std::string& arg, const std::string& assets) {
  if (!arg.empty() && arg.find_first_not_of("0123456789") == std::string::npos) {
    const long n = std::strtol(arg.c_str(), nullptr, 10);
    if (n < 1 || n > kBuiltinPathwayCount)
      throw InputError("--pathway " + arg + ": no such built-in pathway (1.." + std::to_string(kBuiltinPathwayCount) +
                       ", or the path of a pathway .toml file)");
    return builtin_pathway_path(static_cast<int>(n), assets);
  }
  return arg;
}

}  // namespace sh
