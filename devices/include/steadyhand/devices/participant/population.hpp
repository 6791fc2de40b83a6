#pragma once
/// A population of scripted participants: each parameter's range, where it comes from, and the
/// population file (TOML) that holds them (assets/participants/default.toml; docs/participant-model.md).
#include "steadyhand/devices/participant/params.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace sh {

/// A uniform interval [lo, hi] of one parameter (lo == hi: a fixed value).
struct ParamRange {
  double lo = 0.0;
  double hi = 0.0;
};

/// Where a population parameter's range comes from.
enum class ParamSource : std::uint8_t {
  Literature = 0,  ///< a cited measurement of people
  Calibrated = 1,  ///< fitted to the paper's UC row only (scripts/calibrate-participant.py)
  Task = 2,        ///< set by the game, not by the person (start point, aim lead, camera)
  Assumption = 3,  ///< no usable number in the literature and not calibrated: stated, and in the sensitivity table
};

/// "literature", "calibrated", "task" or "assumption".
const char* param_source_name(ParamSource s) noexcept;

/// A population: each parameter of participant i is drawn uniformly from its range by a
/// generator seeded from (seed, i), so participant i is the same whatever else is sampled.
/// The default is the calibrated default population, the same as assets/participants/default.toml
/// (a test keeps the two equal).
struct ParticipantPopulation {
  std::array<ParamRange, kParticipantParamCount> range{};
  std::array<ParamSource, kParticipantParamCount> source{};
  Vec3 view_axis = Vec3::UnitY();

  /// The default population.
  ParticipantPopulation();

  /// The range of parameter `key`; throws ProgramError for an unknown key (a file's keys are
  /// checked where it is read).
  ParamRange& operator[](std::string_view key);
  const ParamRange& operator[](std::string_view key) const;

  /// Participant `index` of this population for `seed`: deterministic, within every range.
  ParticipantParams sample(std::uint64_t seed, std::uint64_t index) const noexcept;

  /// Throws InputError when a range is reversed or leaves the documented range.
  void validate() const;
};

/// Reads a population file (TOML): one key per parameter, each a number (a fixed value) or a
/// table { lo = .., hi = .., source = "literature" | "calibrated" | "task" | "assumption", cite = ".." }; keys
/// not given keep the default population's range. InputError "FILE:LINE: problem".
ParticipantPopulation parse_participant_population(const std::string& text, const std::string& name);
ParticipantPopulation load_participant_population(const std::string& path);

/// The population as a population file (every parameter, with the default population's citations).
std::string participant_population_toml(const ParticipantPopulation& pop);

/// The citation of parameter i's default range ("" when none).
const char* default_param_citation(std::size_t i) noexcept;

}  // namespace sh
