#pragma once
/// The inputs of a headless recorded session (`steadyhand record --device …`). A source produces
/// the pose of every tick: a tool pose (InputKind::ToolPose) or a hand target that drives the
/// simulated handle (InputKind::HandTarget), so that the constraint acts on the tool.
#include "steadyhand/engine/follower.hpp"
#include "steadyhand/engine/session.hpp"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace sh {

class RecordInputSource {
 public:
  virtual ~RecordInputSource() = default;
  /// What the pose means; the session is configured with it.
  virtual InputKind kind() const noexcept = 0;
  /// The pose for the next tick, given the session as it is before that tick (its pathway, the
  /// last output, the simulated handle). No allocation.
  virtual Pose next(const Session& session, double dt) noexcept = 0;
  /// The device's settings, written to the replay header for information.
  virtual std::vector<std::pair<std::string, double>> settings() const = 0;
};

/// The --device names `record` accepts, for help and messages.
inline constexpr const char* kRecordDevices = "follower, handle-follower, scripted";

/// The source for a --device name:
/// - "follower": the kinematic PathFollower's pose is the tool pose (as `steadyhand run`).
/// - "handle-follower": the same pose as the hand target of the simulated handle.
/// - "scripted": participant `participant` of the default population (see make_scripted_participant).
/// The follower's randomness is Rng::derive(seed, 0xf0110e5), as in `steadyhand run`.
/// Throws InputError for an unknown name.
std::unique_ptr<RecordInputSource> make_record_source(const std::string& device, const FollowerSettings& follower,
                                                      std::uint64_t seed, std::uint64_t participant = 0);

/// Participant `index` of the default ParticipantPopulation driving the simulated handle
/// (InputKind::HandTarget), with the same seeds as `steadyhand participant` and the study.
std::unique_ptr<RecordInputSource> make_scripted_participant(std::uint64_t seed, std::uint64_t index);

}  // namespace sh
