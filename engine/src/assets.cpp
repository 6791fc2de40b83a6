#include "steadyhand/engine/assets.hpp"

#include "steadyhand/base/errors.hpp"
#include "steadyhand/engine/pathway_spec.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace sh {

namespace {

namespace fs = std::filesystem;

bool is_assets_folder(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "pathways", ec);
}

// Where an installed binary's assets are: <bindir>/STEADYHAND_ASSETS_FROM_BINDIR (normally
// ../share/steadyhand/assets), found from the running executable so that an installed tree still
// works when it is moved or installed with another --prefix. "" when the executable is unknown.
fs::path beside_the_executable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return (exe.parent_path() / STEADYHAND_ASSETS_FROM_BINDIR).lexically_normal();
}

// The default assets folder: the installed one beside the executable, else the source tree's
// (a binary in the build tree, and the tests), else the configured install location. When none
// holds pathways/, the source tree's, for the error message.
std::string default_assets_dir() {
  const fs::path candidates[] = {beside_the_executable(), STEADYHAND_ASSETS_DIR, STEADYHAND_INSTALLED_ASSETS_DIR};
  for (const fs::path& dir : candidates)
    if (!dir.empty() && is_assets_folder(dir)) return dir.string();
  return STEADYHAND_ASSETS_DIR;
}

}  // namespace

std::string assets_dir(const std::string& explicit_dir) {
  std::string dir = explicit_dir;
  if (dir.empty())
    if (const char* env = std::getenv("STEADYHAND_ASSETS"); env && *env) dir = env;
  if (dir.empty()) dir = default_assets_dir();
  if (!is_assets_folder(dir))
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
