#pragma once
/// Pathway specification files (TOML) and the built-in pathways.
///
/// Format (every length in mm; unknown keys and tables are errors):
///
///     name     = "S-curve"          # required, non-empty string
///     tension  = 0.0                # optional, 0 ≤ tension < 1 (0 = Catmull–Rom), default 0
///     segments = 240                # optional integer in [1, 100000]: centreline segments, default 240
///     points   = [[0, 0, 0], [40, 10, -5], [80, 0, 10], [120, -10, 0]]
///                                   # required: 4 … 1000 rest control points [x, y, z], mm, finite
///     [walk]                        # optional table; every key optional
///     speed_mm_s = 20.0             # control-point speed, mm/s, ≥ 0, default 20
///     bound_mm   = 15.0             # half-width of the box each point stays in around its rest
///                                   # position, mm, ≥ 0, default 15
///     turn_rate  = 1.0              # direction diffusion, rad/√s, ≥ 0 (direction correlation
///                                   # decays as exp(−turn_rate²·t)), default 1
///     seed       = 1                # integer ≥ 0, default 1
///
/// Numbers may be written as TOML integers or floats; inf and nan are rejected.
/// Errors are sh::InputError with one line "FILE:LINE: key: problem" (a missing required key is
/// reported at line 1, where the top-level table starts).
#include "steadyhand/base/errors.hpp"
#include "steadyhand/constraints/types.hpp"
#include "steadyhand/engine/walk.hpp"

#include <string>
#include <vector>

namespace sh {

/// A pathway as specified: constant for a whole game.
struct PathwaySpec {
  std::string name;
  /// Cardinal-spline tension, 0 ≤ tension < 1 (0 = Catmull–Rom).
  double tension = 0.0;
  /// Number of centreline segments (segments + 1 sampled points). 240 over the built-in ~250 mm
  /// pathways (280 for the zigzag) keeps the polyline within ~0.03 mm of the spline as it deforms
  /// (tested), below the capsule-chord ring's own 0.0365 mm error, so more segments buy no
  /// accuracy; the cost per tick grows with them.
  int segments = 240;
  /// The random walk of the control points.
  WalkParams walk;
  /// Rest positions of the control points, mm, at least 4.
  std::vector<Vec3> points;
};

/// Number of built-in pathways (assets/pathways/01.toml … 06.toml).
inline constexpr int kBuiltinPathwayCount = 6;

/// Reads a pathway file. Throws InputError ("FILE:LINE: key: problem") when it cannot be opened
/// or is malformed.
PathwaySpec load_pathway_spec(const std::string& path);

/// The same from TOML text; `name` (e.g. the path) is the FILE of messages.
PathwaySpec parse_pathway_spec(const std::string& text, const std::string& name);

/// "<assets_dir>/pathways/0N.toml" for N in 1…kBuiltinPathwayCount; InputError otherwise.
std::string builtin_pathway_path(int n, const std::string& assets_dir);

/// What is wrong with spec (same rules as the file), or nullopt if valid.
MaybeProblem pathway_spec_error(const PathwaySpec& spec);

}  // namespace sh
