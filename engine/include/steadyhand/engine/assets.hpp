#pragma once
/// Where the bundled assets (pathways, parameters, trajectories) are found.
#include <string>

namespace sh {

/// The assets folder: `explicit_dir` when given, else $STEADYHAND_ASSETS, else the first that has
/// pathways/ of: the installed assets beside the running binary (<bindir>/../share/steadyhand/assets),
/// the source tree's assets/ compiled in at build time, the configured install location
/// (<prefix>/share/steadyhand/assets). Throws InputError when the folder has no pathways/.
std::string assets_dir(const std::string& explicit_dir = "");

/// A pathway argument: "1".."6" for a built-in pathway, or the path of a pathway TOML file.
std::string resolve_pathway(const std::string& arg, const std::string& assets);

}  // namespace sh
