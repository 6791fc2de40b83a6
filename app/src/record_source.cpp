#include "steadyhand/app/record_source.hpp"

#include "steadyhand/engine/errors.hpp"
#include "steadyhand/engine/rng.hpp"

namespace sh {

namespace {

class FollowerSource final : public RecordInputSource {
 public:
  FollowerSource(const FollowerSettings& s, std::uint64_t seed, InputKind kind)
      : settings_(s), follower_(s, Rng::derive(seed, 0xf0110e5ULL)), kind_(kind) {}
  InputKind kind() const noexcept override { return kind_; }
  Pose next(const Session& session, double dt) noexcept override { return follower_.next(session.pathway(), dt); }
  std::vector<std::pair<std::string, double>> settings() const override {
    const FollowerSettings& s = settings_;
    return {{"speed_mm_s", s.speed_mm_s}, {"start_arc_mm", s.start_arc_mm}, {"lag_s", s.lag_s},
            {"lateral_offset_mm", s.lateral_offset_mm}, {"wobble_mm", s.wobble_mm}, {"wobble_hz", s.wobble_hz},
            {"tilt_rad", s.tilt_rad}, {"noise_mm", s.noise_mm}};
  }

 private:
  FollowerSettings settings_;
  PathFollower follower_;
  InputKind kind_;
};

}  // namespace

std::unique_ptr<RecordInputSource> make_scripted_participant(std::uint64_t /*seed*/) {
  throw InputError("--device scripted: the simulated participant is not part of this build yet; "
                   "use --device handle-follower for a recording through the simulated handle");
}

std::unique_ptr<RecordInputSource> make_record_source(const std::string& device, const FollowerSettings& follower,
                                                      std::uint64_t seed) {
  if (device == "follower") return std::make_unique<FollowerSource>(follower, seed, InputKind::ToolPose);
  if (device == "handle-follower") return std::make_unique<FollowerSource>(follower, seed, InputKind::HandTarget);
  if (device == "scripted") return make_scripted_participant(seed);
  throw InputError("--device '" + device + "': unknown device (expected one of " + kRecordDevices + ")");
}

}  // namespace sh
