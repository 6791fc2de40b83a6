#pragma once
/// `steadyhand trace`: run the constraint over a recorded pose trajectory (dfc-conventions.md's
/// CSV contract) and write the wrench, z_t and z_r per tick.
#include "steadyhand/constraints/dfc.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sh {

inline constexpr const char* kTraceInputHeader = "tick,x,y,z,qw,qx,qy,qz,tx,ty,tz,tqw,tqx,tqy,tqz";
inline constexpr const char* kTraceOutputHeader = "tick,fx,fy,fz,mx,my,mz,ztx,zty,ztz,zrx,zry,zrz";

/// One input row: tick, tool pose and target pose (quaternions normalised).
struct TraceRow {
  std::int64_t tick = 0;
  Pose tool;
  Pose target;
};

/// Parses the input CSV text; `name` is used in messages. Throws InputError
/// ("NAME:LINE: column C (name): problem").
std::vector<TraceRow> parse_trace_csv(const std::string& text, const std::string& name);

struct TraceOptions {
  Method method = Method::DFC6;
  std::optional<double> theta;  ///< overrides the parameters file's theta
  std::string params_file;      ///< empty: Table I
  std::string input;
  std::string output;
};

struct TraceSummary {
  std::size_t ticks = 0;
  double theta = 0.0;
  double peak_force_N = 0.0;
  double peak_torque_Nmm = 0.0;
  double work_mJ = 0.0;  ///< cumulative work delivered to the tool
  double max_stored_mJ = 0.0;
  double dissipated_mJ = 0.0;
};

/// Runs the whole command. Throws InputError on any bad input; the output file then is not
/// created (or an existing one is left as it was).
TraceSummary run_trace(const TraceOptions& opt);

}  // namespace sh
